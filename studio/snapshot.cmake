# Filled in by the studio work (issue 6).

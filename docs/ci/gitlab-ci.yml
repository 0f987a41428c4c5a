# GoS Studio in GitLab CI (docs/CI.md): record episodes of your checkpoint, keep the snapshots
# as artifacts, fail on render drift (gos golden) or a token-behaviour regression (gos check),
# and list every image and expectation in the merge request's test report (JUnit).
# Copy to .gitlab-ci.yml (or include it) and set CKPT.
gos-snapshots:
  image: debian:12
  variables:
    CKPT: assets/policy/gos_small.ckpt   # your checkpoint (or --expert)
    OUT: ci-snapshots
    # GOS_CI_POLICY_EPISODES: "open_oven:challenging:4 open_grill:canonical:0"
  script:
    # The README's install command, then the pipeline.
    - scripts/install-deps.sh && scripts/build.sh
    - scripts/ci-snapshots.sh "$CKPT" "$OUT"
  artifacts:
    when: always
    expire_in: 2 weeks
    paths:
      - $OUT/snapshots/
      - $OUT/episodes/*/frames/
      - $OUT/golden/report/
      - $OUT/summary.txt
      - $OUT/log.txt
    reports:
      junit: $OUT/junit/*.xml

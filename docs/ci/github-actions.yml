# GoS Studio in GitHub Actions (docs/CI.md): record episodes of your checkpoint, keep the
# snapshots as artifacts, fail on render drift (gos golden) or a token-behaviour regression
# (gos check), and list every image and expectation in the run's test view (JUnit).
# Copy to .github/workflows/gos-snapshots.yml and set CKPT.
name: gos-snapshots

on:
  push:
  pull_request:

jobs:
  snapshots:
    runs-on: ubuntu-latest
    # The project builds on Debian 12 packages.
    container: debian:12
    env:
      CKPT: assets/policy/gos_small.ckpt   # your checkpoint (or --expert)
      OUT: ci-snapshots
      # GOS_CI_POLICY_EPISODES: "open_oven:challenging:4 open_grill:canonical:0"
    permissions:
      contents: read
      checks: write   # for the JUnit report
    steps:
      - name: Git (for actions/checkout in a bare container)
        run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - name: Install and build (the README's command)
        run: scripts/install-deps.sh && scripts/build.sh
      - name: Record, golden-compare, check
        run: scripts/ci-snapshots.sh "$CKPT" "$OUT"
      - name: Upload snapshots, frames and reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: gos-snapshots
          path: |
            ${{ env.OUT }}/snapshots/
            ${{ env.OUT }}/episodes/*/frames/
            ${{ env.OUT }}/golden/report/
            ${{ env.OUT }}/junit/
            ${{ env.OUT }}/summary.txt
            ${{ env.OUT }}/log.txt
          if-no-files-found: warn
      - name: Publish the JUnit files
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: ${{ env.OUT }}/junit/*.xml
          check_name: gos golden and gos check
          detailed_summary: true

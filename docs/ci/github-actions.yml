# GitHub Actions job for a project verified with fgs-verify: copy to
# .github/workflows/fgs-verify.yml. It validates the specs, runs the verification, publishes
# junit.xml, report.html, report.pdf and results.json as an artifact, writes the markdown
# summary of what changed against the base branch into the job summary, and fails when a
# requirement is not verified (after publishing).
name: fgs-verify
on:
  push:
    branches: [main]
  pull_request:
jobs:
  verify:
    runs-on: ubuntu-24.04
    permissions:
      contents: read
      actions: read            # to download the base branch's results
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Install fgs-verify (everything from PyPI, the PDF's typesetter included)
        run: python -m pip install "fgs-verify @ git+https://github.com/OWNER/fgs-verify@v0.1.0"
      - name: Validate the specs
        run: fgs-verify validate
      - name: Verify
        id: verify
        continue-on-error: true  # exit 1 = a requirement is not verified: publish, then fail
        run: fgs-verify run --out reports
      - name: Publish the reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: fgs-verify-reports
          path: |
            reports/junit.xml
            reports/report.html
            reports/report.pdf
            reports/results.json
            reports/traceability.csv
      - name: Results of the base branch
        if: github.event_name == 'pull_request'
        continue-on-error: true
        env:
          GH_TOKEN: ${{ github.token }}
        run: |
          run_id=$(gh run list --branch "${{ github.base_ref }}" --workflow fgs-verify.yml \
                     --status completed --limit 1 --json databaseId --jq '.[0].databaseId')
          gh run download "$run_id" --name fgs-verify-reports --dir base
      - name: Markdown summary
        if: always()
        run: |
          if [ -f base/results.json ]; then
            fgs-verify diff base/results.json reports/results.json --format markdown >> "$GITHUB_STEP_SUMMARY" || true
          else
            echo "No results of the base branch to compare with." >> "$GITHUB_STEP_SUMMARY"
          fi
      - name: Fail when a requirement is not verified
        if: steps.verify.outcome == 'failure'
        run: exit 1

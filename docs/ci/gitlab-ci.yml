# GitLab CI job for a project verified with fgs-verify: add to .gitlab-ci.yml. It validates
# the specs, runs the verification, publishes junit.xml (as the merge request's test report),
# report.html, report.pdf and results.json as artifacts, posts the markdown summary of what
# changed against the target branch as a merge-request note (needs a project access token
# with the api scope in the CI/CD variable FGS_VERIFY_NOTE_TOKEN), and fails when a
# requirement is not verified.
fgs-verify:
  stage: test
  image: python:3.11-slim
  before_script:
    - apt-get update && apt-get install -y --no-install-recommends git curl
    - python -m pip install "fgs-verify @ git+https://gitlab.com/OWNER/fgs-verify.git@v0.1.0"
  script:
    - fgs-verify validate
    - status=0; fgs-verify run --out reports || status=$?
    - |
      if [ -n "$CI_MERGE_REQUEST_IID" ]; then
        curl --fail --silent --location --header "JOB-TOKEN: $CI_JOB_TOKEN" --output base.json \
          "$CI_API_V4_URL/projects/$CI_PROJECT_ID/jobs/artifacts/$CI_MERGE_REQUEST_TARGET_BRANCH_NAME/raw/reports/results.json?job=$CI_JOB_NAME" || true
        if [ -s base.json ]; then
          fgs-verify diff base.json reports/results.json --format markdown > reports/summary.md || true
        else
          echo "No results of the target branch to compare with." > reports/summary.md
        fi
        if [ -n "$FGS_VERIFY_NOTE_TOKEN" ]; then
          curl --fail --silent --request POST --header "PRIVATE-TOKEN: $FGS_VERIFY_NOTE_TOKEN" \
            --data-urlencode "body@reports/summary.md" \
            "$CI_API_V4_URL/projects/$CI_PROJECT_ID/merge_requests/$CI_MERGE_REQUEST_IID/notes" > /dev/null || true
        fi
      fi
    - exit $status
  artifacts:
    when: always
    expire_in: 30 days
    paths:
      - reports/junit.xml
      - reports/report.html
      - reports/report.pdf
      - reports/results.json
      - reports/traceability.csv
      - reports/summary.md
    reports:
      junit: reports/junit.xml
  rules:
    - if: $CI_PIPELINE_SOURCE == "merge_request_event"
    - if: $CI_COMMIT_BRANCH == $CI_DEFAULT_BRANCH

# Import profile "reqif-ig": the standard attribute names of the ReqIF Implementation Guide
# (prostep ivip / ReqIF IG 1.x) plus fgs-verify's own fgs.* attributes, so that a file
# written by `fgs-verify export reqif` imports back without loss. Names match
# case-insensitively; in each list the first attribute present on an object wins.
name: reqif-ig
description: ReqIF Implementation Guide names (ReqIF.ForeignID, ReqIF.Name, ReqIF.Text, ReqIF.ChapterName) and fgs-verify's fgs.* attributes
types: ["*"]
exclude_types: ["fgs-verify verification case"]
fields:
  id: [ReqIF.ForeignID]
  title: [ReqIF.Name]
  statement: [ReqIF.Text, ReqIF.Description]
  heading: [ReqIF.ChapterName]
  kind: [fgs.Kind]
  rationale: [fgs.Rationale]
  source: [fgs.Source]
  notes: [fgs.Notes]
  method: [fgs.Method]
  status: [fgs.SpecStatus]
  tags: [fgs.Tags]
  criteria: [fgs.Criteria]
relations:
  - type: fgs-verify parent
    source_is: child
  - type: parent
    source_is: child
  - type: satisfies
    source_is: child
  - type: refines
    source_is: child
  - type: derived from
    source_is: child
# fgs-verify's result attributes are outputs of `fgs-verify run`, not inputs.
drop: [fgs.VerificationStatus, fgs.Verdicts, fgs.ResultsDigest]
hierarchy_parents: true
id_prefix: REQ-
sanitize_ids: true
defaults:
  method: analysis

# Import profile "polarion": Siemens Polarion ALM ReqIF exports. Work items carry their id
# (e.g. GBT-123) in ReqIF.ForeignID or "id", the title in ReqIF.Name or "title", the
# description (XHTML) in ReqIF.Text or "description"; link roles "parent" (child -> parent)
# and "refines" / "derived from".
name: polarion
description: Polarion ALM exports (id, title, description, status, verificationMethod; link roles parent, refines)
extends: reqif-ig
types: ["*"]
exclude_types: ["Test Case", "Test Step*", "Defect", "fgs-verify verification case"]
heading_types: ["Heading"]
fields:
  id: [ReqIF.ForeignID, id, ID]
  title: [ReqIF.Name, title]
  statement: [ReqIF.Text, description]
  rationale: [rationale, justification, fgs.Rationale]
  method: [verificationMethod, Verification Method, fgs.Method]
  status: [fgs.SpecStatus]
values:
  method:
    analysis: analysis
    test: test
    inspection: inspection
    demonstration: demonstration
    review: inspection
relations:
  - type: fgs-verify parent
    source_is: child
  - type: parent
    source_is: child
  - type: has parent
    source_is: child
  - type: refines
    source_is: child
  - type: derived from
    source_is: child
  - type: is parent of
    source_is: parent

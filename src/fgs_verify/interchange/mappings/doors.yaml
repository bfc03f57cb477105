# Import profile "doors": IBM DOORS 9.x (classic) and DOORS Next ReqIF exports.
# DOORS classic: "Object Identifier" (prefix + absolute number, e.g. SRS-42) is preferred
# over ReqIF.ForeignID (the bare absolute number); "Object Heading" / ReqIF.ChapterName marks
# a heading, "Object Text" / ReqIF.Text is the statement. DOORS Next: artifacts of type
# "Heading" are headings, "Information" artifacts are not requirements.
name: doors
description: IBM DOORS 9.x and DOORS Next exports (Object Identifier, Object Heading, Object Text, link types Satisfies / Derived From)
extends: reqif-ig
types: ["*"]
exclude_types: ["Information", "Informational", "Comment", "*Picture*", "fgs-verify verification case"]
heading_types: ["Heading", "Section"]
fields:
  id: [Object Identifier, ReqIF.ForeignID, Identifier, Absolute Number]
  title: [ReqIF.Name, Object Short Text, Title, Name]
  statement: [ReqIF.Text, Object Text, Primary Text]
  heading: [ReqIF.ChapterName, Object Heading]
  rationale: [Rationale, Justification, fgs.Rationale]
  source: [Source, Origin, fgs.Source]
  method: [Verification Method, VerificationMethod, Verification, fgs.Method]
  status: [fgs.SpecStatus]
values:
  method:
    A: analysis
    T: test
    I: inspection
    D: demonstration
    Analysis: analysis
    Test: test
    Inspection: inspection
    Review of Design: inspection
    Demonstration: demonstration
relations:
  - type: fgs-verify parent
    source_is: child
  - type: satisfies
    source_is: child
  - type: satisfaction
    source_is: child
  - type: derived from
    source_is: child
  - type: derives from
    source_is: child
  - type: refines
    source_is: child
  - type: decomposes
    source_is: child
  - type: parent-child
    source_is: parent
  - type: decomposed by
    source_is: parent

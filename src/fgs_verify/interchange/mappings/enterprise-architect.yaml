# Import profile "enterprise-architect": Sparx Enterprise Architect ReqIF exports. The
# requirement number is in "Alias" (ReqIF.ForeignID holds the element GUID, the fallback);
# EA's "Derive" and "Realisation" connectors point from the derived element to its source.
name: enterprise-architect
description: Sparx Enterprise Architect exports (Alias, ReqIF.Name, ReqIF.Text / Notes; connectors Derive, Realisation, Trace)
extends: reqif-ig
fields:
  id: [Alias, ReqIF.ForeignID]
  title: [ReqIF.Name, Name]
  statement: [ReqIF.Text, ReqIF.Description, Notes]
relations:
  - type: fgs-verify parent
    source_is: child
  - type: Derive
    source_is: child
  - type: Realisation
    source_is: child
  - type: Refine
    source_is: child

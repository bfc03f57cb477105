# Science objectives GigaBIT's requirements flow down from (Voyer et al., SPIE 2024,
# section "GigaBIT FGS Requirements"). Requirements name these ids in `parents`.
objectives:
  - id: SCI-WL-01
    title: Weak lensing of galaxy clusters
    statement: >-
      Map the distribution of dark matter in galaxy clusters by measuring the weak
      gravitational lensing of background galaxies (SuperBIT's objective, retained).
  - id: SCI-COSMO-01
    title: Cosmology from galaxy clusters
    statement: Probe cosmological parameters through observations of galaxy clusters.
    parents: [SCI-WL-01]
  - id: SCI-GC-01
    title: Globular clusters
    statement: Study globular clusters with high-resolution wide-field imaging.
  - id: SCI-SS-01
    title: Stellar streams
    statement: Study stellar streams with high-resolution wide-field imaging.
  - id: SCI-GW-01
    title: Gravitational-wave follow-up
    statement: Rapid follow-up imaging of gravitational-wave events.
  - id: SCI-GP-01
    title: General-purpose instrument
    statement: Enable a diverse range of science cases as a general-purpose imager.

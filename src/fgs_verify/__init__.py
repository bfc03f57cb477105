"""fgs-verify: model-based requirements verification for balloon-borne Fine Guidance Systems."""

__version__ = "0.1.0"

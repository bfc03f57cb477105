"""Specifications: pydantic schemas of the YAML inputs and their located loader."""

from .loader import LoadedModel, load_model, resolve_model_path
from .model import ModelSpec

__all__ = ["LoadedModel", "ModelSpec", "load_model", "resolve_model_path"]

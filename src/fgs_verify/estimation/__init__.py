"""Kalman fusion of the 300 Hz gyro with the slow, late, quantised FSC centroids."""

from .design import EstimatorDesign, design_estimator

__all__ = ["EstimatorDesign", "design_estimator"]

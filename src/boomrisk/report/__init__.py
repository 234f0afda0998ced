"""Figures and the paper reproduction."""

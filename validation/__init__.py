"""Validation scenarios of the reference thesis (../shared/reference/thesis.toml)."""

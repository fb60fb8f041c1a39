"""Reduced models beside the FE answers: the rigid-body racket."""

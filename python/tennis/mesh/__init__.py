"""Meshes: the ball's cubed-sphere hexahedral layers."""

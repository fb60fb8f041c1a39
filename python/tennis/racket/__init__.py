"""The racket: assembled beam model, mass properties, modes and design by targets."""

"""planning/steps stage."""

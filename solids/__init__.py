"""solids package."""

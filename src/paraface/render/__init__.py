"""Pictures of the analysis and of the animation."""

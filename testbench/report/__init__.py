"""Pictures of episodes and plans (matplotlib, headless)."""

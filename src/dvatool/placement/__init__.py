"""``dvatool place``: where each absorber should go (docs/placement.md)."""

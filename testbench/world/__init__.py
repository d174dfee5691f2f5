"""The simulated world's pure geometry: asset catalogue, layout from a scenario, ground truth."""

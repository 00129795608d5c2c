"""Files the tool writes: staged, atomic results folders with their manifests."""

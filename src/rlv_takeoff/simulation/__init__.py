"""One run: design what the scenario needs, fly the compiled loop, unpack a ``Result`` with its
metrics."""

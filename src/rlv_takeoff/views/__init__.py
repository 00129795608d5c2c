"""Figures, HTML and report sections, drawn from results folders only."""

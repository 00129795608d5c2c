"""Studies over many runs (campaign, envelope, field length, controller comparison, loop analysis,
the paper): each writes a folder of files, drawn by ``views``."""

"""Model validation: an architecture run on a logged drive, compared signal by signal."""

"""glidecli: regenerate and check the figures of A. Miele's 1960 report *Analytical Theory of
the Flight Paths of a Glider over a Flat Earth*."""
__version__ = "0.1.0"

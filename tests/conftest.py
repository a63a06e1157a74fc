"""pytest configuration: import twophase before numpy, so that its one-thread OpenBLAS default
(twophase/__init__.py) takes effect in the test process too."""
import twophase  # noqa: F401

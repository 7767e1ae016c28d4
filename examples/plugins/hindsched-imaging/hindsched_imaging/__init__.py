"""hindsched-imaging: the paper's motivating example (Sec. I, Fig. 2) as a domain plugin —
insertions that fail on slot-location uncertainty, recovered by a mobile imaging agent."""

from hindsched_imaging.plugin import ImagingDomain, ImagingOptions

__version__ = "0.1.0"

__all__ = ["ImagingDomain", "ImagingOptions", "__version__"]

"""OTM, the desktop application and the ``otm`` command: a thin layer over ``core``."""

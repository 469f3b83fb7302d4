"""The science: pure numpy/scipy functions of the report's equations, one module per section.
No I/O, no plotting.  Each function names the equation it implements."""

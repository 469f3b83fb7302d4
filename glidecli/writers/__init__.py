"""Writers: CSV, images and the report, from FigureResult objects.  Each file is written
atomically (a temporary file in the same folder, then a rename)."""

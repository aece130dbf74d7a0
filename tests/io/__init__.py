"""Tests of reading and writing files other than the .otm case file (Excel workbooks)."""

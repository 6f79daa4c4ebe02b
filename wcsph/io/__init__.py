"""Output: atomic files, VTU frames and the ParaView collection, run metadata, gauge CSVs."""

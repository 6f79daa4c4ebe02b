"""The deck: the TOML schema (pydantic v2), loading, ``--set`` overrides and variants.  The top layer of the data
flow (deck -> scene -> engine -> driver -> I/O); it imports no other layer."""

"""The scene: the particles, the derived constants and the engine's records (``Terms``, ``Params``) built once from a
deck, and every check that the set-up is what the deck says.  Imports the deck and the engine's types."""

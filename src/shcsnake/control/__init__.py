"""Controllers: serpenoid (Eqs. 1, 3–5, 7), SHC movement primitives (Eqs. 8–18), steering."""

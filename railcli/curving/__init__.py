"""Steady-state curving: shared helpers (:mod:`.common`), the linear curving solver of thesis
Chapter 4 (:mod:`.linear`) and perfect steering (:mod:`.steering`)."""

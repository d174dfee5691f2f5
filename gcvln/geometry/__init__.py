"""Planar geometry shared by the method and the testbench."""

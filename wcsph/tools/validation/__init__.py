"""Scoring runs against experiments and analytic solutions."""

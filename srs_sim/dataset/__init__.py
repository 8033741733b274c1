"""The labelled card library (issue #25): SPACE.yaml, the seeded draws, one sample's run and labels, Parquet.

ROS-free. ``space_file`` reads and checks SPACE.yaml, ``sample_draw`` draws a
sample's parameters from (seed, index), ``sample_run`` runs it to its
periodic steady state and takes its cards and labels, ``design_run`` runs a
design's samples (twins as one batch), ``card_table`` writes
and reads the Parquet parts, ``library_run`` runs a whole library (workers,
progress, resume) and ``card_grid`` draws example cards per class.
"""

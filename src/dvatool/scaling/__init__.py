"""Full scale <-> roller-rig scale by the similitude laws of seed §5.1 (``dvatool scale``).

Modules: :mod:`~dvatool.scaling.rules` (the one table: key -> dimension, hence power of e),
:mod:`~dvatool.scaling.scale` (scaling of input files, JSON results and the receptance CSV),
:mod:`~dvatool.scaling.report` (the table as ``--explain`` prints it). The dimensions are in
:mod:`dvatool.units`.
"""

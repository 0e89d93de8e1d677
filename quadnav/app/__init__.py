"""The Hydra edge: the only package of quadnav that imports hydra or omegaconf.

- ``cli``: the ``quadnav`` and ``quadnav-report`` commands;
- ``config``: composing the config (``compose``) and building a stage from an option
  (``build``, ``check_target``);
- ``runner``: one composed config in, one run directory out (it builds the stages and
  hands plain values to ``quadnav.pipeline``);
- ``rows``: a result row's identity columns from the config (choices, overrides, labels);
- ``overrides``: checking the command line before Hydra runs;
- ``progress``: sweep progress, the end-of-sweep verdict and report callbacks.

Everything else takes plain values (numpy arrays, dataclasses, paths), so a notebook or a
script can call the stages directly.
"""

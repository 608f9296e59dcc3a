"""The optional C extension of dvatool (everything else is in pyproject.toml).

``dvatool.simulate._ckernel`` is the ETD2RK time loop of ``dvatool simulate`` in C;
``dvatool.design.optimise._cpeak`` the optimisers' peak objective and Nelder-Mead. Both are
optional: where no C compiler is there, the install goes on without them; the loop then runs
under numba (a dependency), which costs a one-off compilation and ~0.5 s of start-up per run,
and the searches on numpy (several times slower; README: Dependencies).
"""

import sys

from setuptools import Extension, setup

# GCC and Clang flags; MSVC (Windows) does not know them and optimises (/Ox) by default
FLAGS = [] if sys.platform == "win32" else ["-O2", "-std=c99", "-fno-fast-math"]

setup(
    ext_modules=[
        Extension(
            "dvatool.simulate._ckernel",
            ["src/dvatool/simulate/_ckernel.c"],
            extra_compile_args=FLAGS,
            optional=True,
        ),
        Extension(
            "dvatool.design.optimise._cpeak",
            ["src/dvatool/design/optimise/_cpeak.c"],
            extra_compile_args=FLAGS,
            optional=True,
        ),
    ]
)

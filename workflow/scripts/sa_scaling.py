"""Thin adapter: cost per particle-step against N."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

os.environ["NUMBA_NUM_THREADS"] = str(snakemake.threads)  # before numba is imported

from proliferate.speed_accuracy.scaling import scaling_study  # noqa: E402
from proliferate.io import write_dataset  # noqa: E402

s = snakemake.params.study
write_dataset(scaling_study(sizes=s["sizes"], a_d=s["a_d"], threads=snakemake.threads), snakemake.output[0])

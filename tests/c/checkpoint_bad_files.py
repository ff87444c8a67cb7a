"""Makes the files the bad_restart_* tests restart from (run by ctest as the fixture checkpoint_bad_files):
  DIR/ckpt_p36.h5        a checkpoint of periodic36 (the scene the bad_* tests run)
  DIR/ckpt_truncated.h5  its first half
  DIR/ckpt_foreign.h5    an HDF5 file of another program
  DIR/ckpt_output.h5     spam's particle output, not a checkpoint
  DIR/ckpt_couette.h5    a checkpoint of another scene (channel)
  DIR/ckpt_dim1.h5       a checkpoint of the periodic36 options in one dimension
  DIR/ckpt_future.h5     ckpt_p36.h5 as a future spam might write it: format_version 2, /state gone (a new
                         layout); refused by its version before anything else is read
usage: checkpoint_bad_files.py SPAM SCENES DIR"""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

spam, scenes, d = sys.argv[1:4]
p36 = ["-options_file", os.path.join(scenes, "periodic36.opts")]


def run(opts):
    r = subprocess.run([spam] + opts, capture_output=True, text=True)
    if r.returncode:
        sys.exit(f"FAILED: {' '.join([spam] + opts)}:\n{r.stdout}{r.stderr}")


run(p36 + ["-ts_max_steps", "2", "-spam_checkpoint", f"{d}/ckpt_p36.h5", "-spam_checkpoint_every", "2", "-spam_output", f"{d}/ckpt_output.h5"])
run(["-options_file", os.path.join(scenes, "couette.opts"), "-ts_max_steps", "1", "-spam_checkpoint", f"{d}/ckpt_couette.h5", "-spam_checkpoint_every", "1"])
run(p36 + ["-spam_dim", "1", "-spam_lattice_n", "36", "-ts_max_steps", "1", "-spam_checkpoint", f"{d}/ckpt_dim1.h5", "-spam_checkpoint_every", "1"])
data = open(f"{d}/ckpt_p36.h5", "rb").read()
with open(f"{d}/ckpt_truncated.h5", "wb") as fp:
    fp.write(data[: len(data) // 2])
with h5py.File(f"{d}/ckpt_foreign.h5", "w") as h:
    h["temperature"] = np.arange(10.0)
    h.attrs["creator"] = "another program"
shutil.copyfile(f"{d}/ckpt_p36.h5", f"{d}/ckpt_future.h5")
with h5py.File(f"{d}/ckpt_future.h5", "r+") as h:
    h.attrs.modify("format_version", np.int32(2))  # the attribute's own type (int32)
    del h["state"]
print("ok")

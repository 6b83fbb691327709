"""mast: min-max time pursuit, consensus over switching graphs with dwell-time certificates,
quadrotor k_theta identification and lane-less traffic, from Python.

Units are in the names (``_m``, ``_mps``, ``_mps2``, ``_s``, ``_rad``); arrays are NumPy float64.
Bad input raises ValueError with mast's own message (file:line:column, key, value and limit for
configs); a solver that fails is reported in the result's ``status``, not raised. Long calls
release the GIL, so Python threads can run several at once.

    import mast
    mast.time_optimal_transfer(0.0, 0.0, 1.0, 0.0, 2.0)["duration_s"]        # 1.4142...
    mast.certify([A1, A2])["lmi"]                                              # Geromel-Colaneri, s
"""
import json
import math
import os

import numpy as np

from ._core import (  # noqa: F401 (re-exported)
    __version__,
    certify,
    critical_exchange,
    experiments_dir,
    fit_k_theta,
    min_time_collocation,
    pursuit_existence,
    pursuit_link_time,
    read_trajectories,
    run,
    sampled_consensus_spectral_radius,
    shipped_configs,
    solver_names,
    tree_time_bound,
)
from . import _core

__all__ = [
    "__version__", "certify", "critical_exchange", "experiments_dir", "fit_k_theta", "fit_traffic",
    "min_time_collocation", "pursuit_existence", "pursuit_link_time", "read_trajectories", "run",
    "run_experiment", "sampled_consensus_spectral_radius", "shipped_configs", "simulate_traffic",
    "solver_names", "time_optimal_transfer", "toml_text", "transfer_outputs", "tree_time_bound",
]


TRANSFER_OUTPUTS = ("duration_s", "switch_time_s", "first_sign", "first_arc_s", "second_arc_s",
                    "peak_velocity_mps")


def transfer_outputs(shape):
    """Arrays for time_optimal_transfer(..., out=...): float64, first_sign int8, of `shape`."""
    return {k: np.empty(shape, dtype=np.int8 if k == "first_sign" else np.float64) for k in TRANSFER_OUTPUTS}


def time_optimal_transfer(x0_m, v0_mps, xf_m, vf_mps, accel_max_mps2, out=None):
    """Minimum-time transfer of x'' = u, |u| <= accel_max_mps2, from (x0_m, v0_mps) to
    (xf_m, vf_mps) in closed form (thesis (3.19)-(3.20)), over NumPy arrays that broadcast.

    Returns a dict of arrays of the broadcast shape (floats and ints for scalar input):
    duration_s, switch_time_s (after the start), first_sign (of the first input: +1, -1, 0 at
    the target), first_arc_s, second_arc_s and peak_velocity_mps. With out= (a dict from
    transfer_outputs(shape)) the results are written there and `out` is returned: for repeated
    large batches this saves allocating, and the kernel zeroing, new memory each call. Raises
    ValueError naming the first bad case (accel_max_mps2 must be finite and > 0, the states
    finite).
    """
    args = (x0_m, v0_mps, xf_m, vf_mps, accel_max_mps2)
    if out is None and all(type(v) in (float, int) for v in args):
        try:
            return _core._time_optimal_transfer_scalar(*args)
        except ValueError as e:
            raise ValueError(f"case 0: {e}") from None
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in args))
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a).reshape(-1) for a in arrays]
    if out is None:
        result = transfer_outputs(shape)
    elif not isinstance(out, dict):
        raise ValueError("out: must be a dict of arrays from mast.transfer_outputs(shape)")
    else:
        result = out
    views = {}
    for k in TRANSFER_OUTPUTS:
        if k not in result:
            raise ValueError(f"out: missing array '{k}'")
        if np.shape(result[k]) != shape:
            raise ValueError(f"out['{k}']: shape {np.shape(result[k])}, the inputs broadcast to {shape}")
        if not isinstance(result[k], np.ndarray) or not result[k].flags.c_contiguous:
            raise ValueError(f"out['{k}']: must be a C-contiguous NumPy array (see mast.transfer_outputs)")
        views[k] = result[k].reshape(-1)  # a view: contiguous
    _core._time_optimal_transfer_into(*flat, views)
    if out is None and shape == ():
        return {k: v.item() for k, v in result.items()}
    return result


def _toml_key(key):
    key = str(key)
    if key and all(c.isalnum() or c in "_-" for c in key):
        return key
    return json.dumps(key)


def _toml_value(value, where):
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, f"{where}[{i}]") for i, v in enumerate(value)) + "]"
    if isinstance(value, os.PathLike):
        return json.dumps(os.fspath(value))
    raise ValueError(f"{where}: a {type(value).__name__} has no TOML form")


def _is_table_array(value):
    return isinstance(value, (list, tuple)) and len(value) > 0 and all(isinstance(v, dict) for v in value)


def _toml_table(table, path, lines):
    for key, value in table.items():
        if not isinstance(value, dict) and not _is_table_array(value):
            lines.append(f"{_toml_key(key)} = {_toml_value(value, '.'.join(path + [str(key)]))}")
    for key, value in table.items():
        name = path + [_toml_key(key)]
        if isinstance(value, dict):
            lines.append("")
            lines.append("[" + ".".join(name) + "]")
            _toml_table(value, name, lines)
        elif _is_table_array(value):
            for element in value:
                lines.append("")
                lines.append("[[" + ".".join(name) + "]]")
                _toml_table(element, name, lines)


def toml_text(config):
    """The TOML text of a config dict (tables as dicts, arrays of tables as lists of dicts,
    matrices as nested lists or 2-D arrays): what run_experiment gives mast for a dict."""
    if not isinstance(config, dict):
        raise ValueError(f"a config must be a dict, not a {type(config).__name__}")
    lines = []
    _toml_table(config, [], lines)
    return "\n".join(lines).lstrip("\n") + "\n"


def run_experiment(config, kind=None, base_dir=None):
    """Runs an experiment config in memory, without writing files or figures.

    config: a path to a TOML config, or a dict with the same tables (``{"experiment": {"kind":
    ...}, ...}``); relative data paths in a dict resolve against base_dir (default: the current
    folder). kind: the experiment kind the config must be (set in a dict that has none).
    Returns a dict: kind, description, inputs, outputs (as in summary.json), tables ({name:
    {column: array}}), texts, success and status. Raises ValueError for a bad config.
    """
    if isinstance(config, dict):
        config = {k: (dict(v) if isinstance(v, dict) else v) for k, v in config.items()}
        head = config.setdefault("experiment", {})
        if kind is not None:
            if head.get("kind", kind) != kind:
                raise ValueError(f"experiment.kind '{head['kind']}': this call runs '{kind}' configs")
            head["kind"] = kind
        folder = os.fspath(base_dir) if base_dir is not None else os.getcwd()
        result = _core._run_config_text(toml_text(config), os.path.join(folder, "<dict>.toml"))
    else:
        path = os.fspath(config)
        try:
            with open(path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ValueError(f"{path}: cannot open config file ({e.strerror})") from None
        result = _core._run_config_text(text, path)
        if kind is not None and result["kind"] != kind:
            raise ValueError(f"{path}: experiment.kind '{result['kind']}': this call runs '{kind}' configs")
    return result


def fit_traffic(config, base_dir=None):
    """Identifies the lane-less model (thesis 8.4) from trajectories, beside the IDM and
    constant-velocity baselines: a ``traffic_fit`` config as a path or a dict (see README, config
    keys). Returns run_experiment's dict: outputs holds the estimates with standard errors and
    the metrics of every calibration and validation case; tables the predictions."""
    return run_experiment(config, kind="traffic_fit", base_dir=base_dir)


def simulate_traffic(scene, base_dir=None):
    """Simulates a lane-less traffic scene (thesis 7-8): a ``traffic_lane_less`` config as a path
    or a dict (road, cones, model, simulation, vehicles). Returns run_experiment's dict: tables
    trajectories (t_s, id, x, y, vx, vy per output step), edges (the influence graphs over
    time) and switches; outputs the theorem checks and the certificate."""
    return run_experiment(scene, kind="traffic_lane_less", base_dir=base_dir)

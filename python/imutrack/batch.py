"""A dataset of logs replayed on a Dask cluster, or on this machine's cores, into the table of
`imutrack replay --batch`.

    table = imutrack.batch.replay_many("recordings/broad", client=client, mode="9d")
    python3 -m imutrack.batch recordings/broad --scheduler tcp://HOST:8786 --table scores.csv

Every NAME.csv[.gz] with NAME_truth.csv[.gz] beside it (and NAME_movement_segments.csv, when there
is one) is replayed by imutrack.replay() with the same options: on the workers of a
dask.distributed Client, or without one in local processes. Each log's figures come back to the
caller, and the table is made of them by the same C++ as the command line's, to the digit. A log
whose replay fails is a row with its error; a worker that dies while it replays one is replaced by
another, as the scheduler retries its tasks (Dask's allowed-failures).
"""
import argparse
import concurrent.futures
import csv
import io
import os
import pathlib
import sys

from . import _core

class BatchTable:
    """The table of a batch: rows as `replay --batch --table` writes them (one per log, then mean
    and total), and the logs whose replay failed."""

    def __init__(self, figures):
        self.figures = figures
        self.csv = _core.batch_table(figures, "csv")
        self.markdown = _core.batch_table(figures, "markdown")
        self.rows = list(csv.DictReader(io.StringIO(self.csv)))
        self.failed = {f["name"]: f["error"] for f in figures if f.get("error")}


def replay_log(log, options, output_dir=None):
    """Replays one log (a dict of find_batch_logs) and returns its figures, or its error: the
    task a worker runs."""
    kwargs = dict(options)
    if output_dir is not None:
        suffix = {"jsonl": ".jsonl", "tum": ".tum"}.get(kwargs.get("format", "csv"), ".csv")
        kwargs["output"] = str(pathlib.Path(output_dir) / (log["name"] + suffix))
    try:
        r = _core.replay(log["log"], truth=log["truth"], segments=log["segments"],
                         estimates=False, **kwargs)
    except Exception as e:  # the row says what stopped this log; the others go on
        return {"name": log["name"], "error": str(e)}
    # replay()'s summary is what the table reads its figures from (batch_table's fields).
    return {"name": log["name"], **r}


def _failed(log, error):
    return {"name": log["name"], "error": f"{type(error).__name__}: {error}"}


def _on_cluster(client, logs, options, output_dir, on_done):
    from distributed import as_completed

    futures = client.map(replay_log, logs, options=options, output_dir=output_dir, pure=False,
                         key=[f"imutrack-replay-{log['name']}" for log in logs])
    index = {f.key: i for i, f in enumerate(futures)}
    figures = [None] * len(logs)
    for done, future in enumerate(as_completed(futures), 1):
        i = index[future.key]
        try:
            figures[i] = future.result()
        except Exception as e:  # the task failed on every worker it was given (KilledWorker)
            figures[i] = _failed(logs[i], e)
        if on_done:
            on_done(done)
    return figures


def _on_processes(jobs, logs, options, output_dir, on_done):
    figures = [None] * len(logs)
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(replay_log, log, options, output_dir): i
                   for i, log in enumerate(logs)}
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            i = futures[future]
            try:
                figures[i] = future.result()
            except Exception as e:  # the process died (BrokenProcessPool)
                figures[i] = _failed(logs[i], e)
            if on_done:
                on_done(done)
    return figures


def replay_many(paths, client=None, jobs=None, output_dir=None, on_done=None, **options):
    """Replays every log of `paths` (folders or logs, as `replay --batch` takes them) with
    imutrack.replay()'s options (mode, offline, calibration, time, ...) and returns their
    BatchTable. client: a dask.distributed Client, whose workers replay the logs; without one,
    `jobs` local processes (default: one per CPU it may use). output_dir: each log's orientation
    written there as NAME.csv (.jsonl, .tum by `format`). on_done(n) is called as the n-th log is
    done."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    logs = _core.find_batch_logs([str(p) for p in paths])
    if output_dir is not None:
        pathlib.Path(output_dir).mkdir(parents=True, exist_ok=True)
    if client is not None:
        figures = _on_cluster(client, logs, options, output_dir, on_done)
    else:
        figures = _on_processes(jobs or len(os.sched_getaffinity(0)), logs, options, output_dir, on_done)
    return BatchTable(figures)


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m imutrack.batch",
        description="Replay every log with truth beside it on a Dask cluster (or local "
                    "processes) and print the table of `imutrack replay --batch`.")
    parser.add_argument("paths", nargs="+", help="folders of NAME.csv[.gz] logs, or logs")
    parser.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:8786 "
                        "(default: local processes)")
    parser.add_argument("-j", "--jobs", type=int,
                        help="local processes (default: one per CPU it may use)")
    parser.add_argument("--table", help="also write the table as CSV here (- for stdout)")
    parser.add_argument("--output-dir", help="write each log's orientation here as NAME.csv")
    parser.add_argument("--mode", default="auto", choices=["gyro", "6d", "9d", "auto"])
    parser.add_argument("--offline", action="store_true", help="smooth forward and backward")
    parser.add_argument("--calibration", default="", help="a calibration file (imutrack calibrate)")
    parser.add_argument("--time", default="auto", choices=["auto", "as-given", "regular"])
    args = parser.parse_args(argv)
    options = dict(mode=args.mode, offline=args.offline, calibration=args.calibration,
                   time=args.time)
    # Run as `python3 -m`, this file is __main__; the tasks must name the package's module, which
    # a worker imports, not this one.
    from imutrack import batch

    client = None
    try:
        if args.scheduler:
            from distributed import Client
            client = Client(args.scheduler)
        table = batch.replay_many(args.paths, client=client, jobs=args.jobs,
                                  output_dir=args.output_dir, **options)
    except (OSError, ValueError) as e:
        print(f"python3 -m imutrack.batch: {e}", file=sys.stderr)
        return 2
    finally:
        if client is not None:
            client.close()
    print(table.markdown, end="", file=sys.stderr if args.table == "-" else sys.stdout)
    if args.table == "-":
        sys.stdout.write(table.csv)
    elif args.table:
        # Whole or not at all: an earlier table stays as it was until this one is complete.
        partial = pathlib.Path(args.table + ".partial")
        partial.write_text(table.csv)
        partial.replace(args.table)
    for name, error in table.failed.items():
        print(f"{name}: {error}", file=sys.stderr)
    return 1 if table.failed else 0


if __name__ == "__main__":
    sys.exit(main())

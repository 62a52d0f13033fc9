"""``guidesim serve --classroom`` and the join code of the shared robot on a open host."""

from __future__ import annotations

import argparse
import signal
import sys
import threading

from app.classroom.gate import (
    ENV_CODE,
    ENV_STUDENT,
    ENV_TEACHER,
    CodeError,
    Codes,
    Gate,
    pick_code,
)

LOOPBACK = ("127.0.0.1", "localhost", "::1")


def add_arguments(s: argparse.ArgumentParser) -> None:
    s.add_argument("--classroom", action="store_true", help="a robot per student, a teacher page")
    s.add_argument("--max-students", type=int, default=30, help="classroom size (--classroom)")
    s.add_argument(
        "--student-code", default=None, help=f"student join code (else ${ENV_STUDENT}, else random)"
    )
    s.add_argument(
        "--teacher-code", default=None, help=f"teacher join code (else ${ENV_TEACHER}, else random)"
    )
    s.add_argument(
        "--code",
        default=None,
        help=f"join code of the shared robot off loopback (else ${ENV_CODE}, else random)",
    )
    s.add_argument(
        "--grace", type=float, default=120.0, help="seconds a student's robot outlives its page"
    )
    s.add_argument("--workers", type=int, default=None, help="simulation processes (one per core)")


def shared_gate(args: argparse.Namespace) -> Gate | None:
    """The single shared robot on a non-loopback host asks for a code (None on loopback)."""
    if args.host in LOOPBACK:
        return None
    return Gate(Codes({"user": pick_code(args.code, ENV_CODE, "--code")}))


def cmd_classroom(args: argparse.Namespace) -> int:
    from app.classroom.app import ClassroomApp

    try:
        student = pick_code(args.student_code, ENV_STUDENT, "--student-code")
        teacher = pick_code(args.teacher_code, ENV_TEACHER, "--teacher-code")
    except CodeError as exc:
        print(f"guidesim: error: {exc}", file=sys.stderr)
        return 2
    if student == teacher:
        print("guidesim: error: the student and teacher codes must differ", file=sys.stderr)
        return 2
    if not 1 <= args.max_students <= 500:
        print("guidesim: error: --max-students must be in 1..500", file=sys.stderr)
        return 2
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    app = ClassroomApp(
        student_code=student,
        teacher_code=teacher,
        host=args.host,
        port=args.port,
        max_students=args.max_students,
        grace_s=args.grace,
        workers=args.workers,
        data_dir=args.data_dir,
        shadows=not args.no_shadows,
    ).start()
    urls = app.urls()
    print(
        f"guidesim: classroom for up to {args.max_students} students (Ctrl-C to stop)\n"
        f"  students: {urls['student']}\n  teacher:  {urls['teacher']}",
        flush=True,
    )
    try:
        while not stop.wait(0.5):
            pass
    finally:
        app.stop()
    print("guidesim: stopped", flush=True)
    return 0

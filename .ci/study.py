#!/usr/bin/env python3
"""A minimal client of the coordinator for the CI scripts (standard library only).

  study.py submit URL SPEC.json          -> prints the new study's id
  study.py wait URL ID [--evaluated N]   -> waits until the study is over (or has N
                                            evaluated designs); prints its state
  study.py status URL ID                 -> prints "STATE DESIGNS_EVALUATED"
  study.py designs URL ID OUT.json       -> writes the study's designs
  study.py same A.json B.json            -> exit 0 iff the two design lists are equal
                                            (index, phase, state, variables, objective,
                                            constraints, feasibility, failure; numbers
                                            bit for bit)
The token is $ROTOR_TOKEN.
"""
import json
import os
import sys
import time
import urllib.request


def call(url, path, body=None):
    req = urllib.request.Request(url + path, method="POST" if body is not None else "GET")
    req.add_header("Authorization", "Bearer " + os.environ["ROTOR_TOKEN"])
    data = None
    if body is not None:
        data = json.dumps(body).encode()
        req.add_header("Content-Type", "application/json")
    with urllib.request.urlopen(req, data, timeout=30) as r:
        return json.loads(r.read())


def main(argv):
    cmd = argv[1]
    if cmd == "submit":
        spec = json.load(open(argv[3]))
        print(call(argv[2], "/v1/studies", spec)["id"])
    elif cmd == "wait":
        url, sid = argv[2], argv[3]
        want = int(argv[5]) if len(argv) > 5 and argv[4] == "--evaluated" else None
        deadline = time.time() + float(os.environ.get("WAIT_S", "900"))
        while time.time() < deadline:
            s = call(url, "/v1/studies/" + sid)
            if s["state"] in ("finished", "failed", "cancelled"):
                print(s["state"])
                return 0
            if want is not None and s["designs_evaluated"] >= want:
                print(s["state"])
                return 0
            time.sleep(0.5)
        print("timed out", file=sys.stderr)
        return 1
    elif cmd == "status":
        s = call(argv[2], "/v1/studies/" + argv[3])
        print(s["state"], s["designs_evaluated"])
    elif cmd == "designs":
        json.dump(call(argv[2], "/v1/studies/%s/designs" % argv[3]), open(argv[4], "w"))
    elif cmd == "same":
        a, b = json.load(open(argv[2])), json.load(open(argv[3]))
        if isinstance(a, dict):
            a = a["designs"]
        if isinstance(b, dict):
            b = b["designs"]
        # The fields both `rotor run --json` and the REST view carry; json.load
        # gives floats by their shortest round-trip repr: equal floats, equal bits.
        keys = ("index", "phase", "state", "variables", "objective", "constraints",
                "feasible", "failure")
        a = [{k: d.get(k) for k in keys} for d in a]
        b = [{k: d.get(k) for k in keys} for d in b]
        if a != b:
            for i, (x, y) in enumerate(zip(a, b)):
                if x != y:
                    print("design %d differs:\n  %s\n  %s" % (i, x, y), file=sys.stderr)
                    break
            print("%d vs %d designs" % (len(a), len(b)), file=sys.stderr)
            return 1
        print("identical: %d designs" % len(a))
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

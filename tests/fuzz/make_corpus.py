#!/usr/bin/env python3
"""Writes the seed corpora in tests/fuzz/corpus/ from real files (tests/fuzz/README.md).

  worlds      hw/sim/worlds/*.json and tests/e2e/*world*.json, as they are
  config      deploy/debian/autochaird.json, the README's device snippets, and the defaults
              (`autochaird --print-config`, given as --print-config FILE)
  map_import  a 40 x 32 crop of ../shared/data/maps/intel.pgm, as P5, P2 and PNG, under the
              map's own YAML (trinary), and in scale and raw mode
  serial      the documented frames of tests/hw/serial/protocol_test.cc, one of each type
  ws_message  the messages the browser app sends (web/) and the ws_hub tests' messages
  http        the requests of tests/server/api/api_handler_test.cc, one or a few per file

The seeds are checked in, so this runs only to change them; crash inputs found by fuzzing are
added beside them by hand (named crash-<what>).
"""
import argparse
import base64
import json
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")


def write(target, name, data):
    os.makedirs(os.path.join(OUT, target), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(OUT, target, name), "wb") as f:
        f.write(data)


def read(*path):
    with open(os.path.join(ROOT, *path), "rb") as f:
        return f.read()


# --- serial: SYNC0 SYNC1 TYPE SEQ LEN PAYLOAD CRC_LO CRC_HI (hw/serial/protocol.h) ---
def crc16(data, crc=0xFFFF):
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else crc << 1
            crc &= 0xFFFF
    return crc


def frame(ftype, seq, payload):
    body = bytes([ftype, seq, len(payload)]) + payload
    return b"\xA5\x5A" + body + struct.pack("<H", crc16(body))


def serial():
    command = bytes.fromhex("A55A01070232EC45DB")  # protocol_test.cc: Command{50, -20}, seq 7
    encoder = bytes.fromhex("A55A822A0C40E20100E803000018FCFFFF130F")  # EncoderReport{123456,..}
    assert frame(0x01, 7, bytes([0x32, 0xEC])) == command
    assert frame(0x82, 0x2A, struct.pack("<Iii", 123456, 1000, -1000)) == encoder
    status = frame(0x81, 3, struct.pack("<IBBBHbb", 0xFFFFFFFF, 1, 5, 255, 0xFFFF, -100, 100))
    fault = frame(0x83, 7, struct.pack("<BH", 1, 0xFFFF))
    write("serial", "command", command)
    write("serial", "encoder", encoder)
    write("serial", "status", status)
    write("serial", "fault", fault)
    # A board's stream: the tail of a frame (port opened mid-frame), garbage, a flipped bit.
    broken = bytearray(command)
    broken[5] ^= 0x04
    write("serial", "stream", encoder[7:] + status + b"\x00\xff\xa5" + bytes(broken) + encoder + fault)


# --- map_import: YAML, NUL, image ---
def crop_intel(x0=400, y0=304, w=40, h=32):
    data = read("..", "shared", "data", "maps", "intel.pgm")
    magic, dims, maxval, pixels = data.split(b"\n", 3)
    assert magic == b"P5" and maxval == b"255"
    width, _ = map(int, dims.split())
    return w, h, bytes(b for y in range(y0, y0 + h) for b in pixels[y * width + x0:y * width + x0 + w])


def png_gray(w, h, pixels):
    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
    raw = b"".join(b"\x00" + pixels[y * w:(y + 1) * w] for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def map_import():
    yaml = read("..", "shared", "data", "maps", "intel.yaml").decode()
    w, h, pixels = crop_intel()
    p5 = b"P5\n%d %d\n255\n" % (w, h) + pixels
    rows = [" ".join(str(b) for b in pixels[y * w:(y + 1) * w]) for y in range(h)]
    p2 = ("P2\n# intel.pgm, cropped\n%d %d\n255\n" % (w, h) + "\n".join(rows) + "\n").encode()
    png = png_gray(w, h, pixels)
    write("map_import", "intel_p5", yaml.encode() + b"\0" + p5)
    write("map_import", "intel_p2", yaml.replace("intel.pgm", "intel_p2.pgm").encode() + b"\0" + p2)
    write("map_import", "intel_png", yaml.replace("intel.pgm", "intel.png").encode() + b"\0" + png)
    scale = yaml.replace("mode: trinary", "mode: scale").replace("negate: 0", "negate: 1")
    write("map_import", "intel_scale_negate", scale.encode() + b"\0" + p5)
    write("map_import", "intel_raw", yaml.replace("mode: trinary", "mode: raw").encode() + b"\0" + p5)
    return yaml, p5


# --- http: raw requests; "Bearer operator|rider|viewer" become real tokens (http_fuzz.cc) ---
def request(method, target, token="", body=None):
    lines = ["%s %s HTTP/1.1" % (method, target), "Host: chair.local:8080"]
    if token:
        lines.append("Authorization: Bearer " + token)
    payload = b""
    if body is not None:
        payload = (body if isinstance(body, str) else json.dumps(body)).encode()
        lines.append("Content-Type: application/json")
        lines.append("Content-Length: %d" % len(payload))
    return ("\r\n".join(lines) + "\r\n\r\n").encode() + payload


def http(yaml, p5):
    write("http", "livez", request("GET", "/livez"))
    write("http", "readyz_status", request("GET", "/readyz") + request("GET", "/api/v1/status", "rider"))
    write("http", "openapi", request("GET", "/api/v1/openapi.json"))
    write("http", "me_accounts", request("GET", "/api/v1/me", "viewer") +
          request("POST", "/api/v1/accounts", "operator", {"name": "tab", "role": "rider"}) +
          request("GET", "/api/v1/accounts", "operator"))
    small = yaml.replace("intel.pgm", "m.pgm")
    imp = {"name": "home", "yaml": small, "image_base64": base64.b64encode(p5).decode(), "note": "seed"}
    v = "/api/v1/maps/1/versions/1"
    write("http", "import_export", request("POST", "/api/v1/maps/import", "operator", imp) +
          request("GET", "/api/v1/maps", "viewer") + request("GET", "/api/v1/jobs/1", "viewer") +
          request("GET", v + "/export/map.yaml", "viewer") +
          request("GET", v + "/export/map.pgm?mode=raw", "viewer") +
          request("GET", v + "/export/keepout.pgm", "viewer"))
    square = [[-20.0, -24.0], [-19.5, -24.0], [-19.5, -23.5], [-20.0, -23.5]]
    write("http", "changes", request("POST", "/api/v1/maps/1/changes", "operator", {
        "parent": 1, "note": "wall and places",
        "edits": [{"shape": "rectangle", "value": "occupied", "min": [-20.0, -24.0], "max": [-19.8, -23.8]}],
        "destinations": [{"name": "kitchen", "pose": {"x": -20.1, "y": -23.9, "yaw": 1.0}}],
        "zones": [{"name": "stairs", "kind": "keep_out", "polygon": square}]}))
    write("http", "places", request("POST", "/api/v1/maps/1/destinations", "operator",
                                    {"name": "hall", "pose": {"x": -20.0, "y": -23.0}}) +
          request("POST", "/api/v1/maps/1/zones", "operator",
                  {"name": "z", "kind": "slow", "speed_limit": 0.3, "polygon": [[0, 0], [1, 0], [1, 1]]}) +
          request("POST", v + "/approve", "operator", {}) + request("POST", v + "/activate", "operator", {}))
    write("http", "goals", request("POST", "/api/v1/goals", "rider", {"pose": {"x": 1, "y": 1}}) +
          request("POST", "/api/v1/goals", "rider", {"destination": "kitchen"}) +
          request("GET", "/api/v1/goals/current", "rider") +
          request("POST", "/api/v1/goals/cancel", "rider", {}))
    write("http", "motion", request("POST", "/api/v1/stop", "rider", {"reason": "test"}) +
          request("POST", "/api/v1/resume", "rider", {}) +
          request("PUT", "/api/v1/mode", "operator", {"mode": "mapping"}) +
          request("POST", "/api/v1/initial_pose", "operator", {"x": 1, "y": 2, "yaw": 0.5}) +
          request("POST", "/api/v1/teleop", "operator", {"linear": 0.2, "angular": 0.1}) +
          request("POST", "/api/v1/door/traverse", "rider", {}))
    write("http", "metrics_audit", request("GET", "/metrics", "operator") +
          request("GET", "/api/v1/audit?limit=5", "operator"))
    write("http", "errors", request("POST", "/api/v1/maps", "operator", {"name": "a", "x": 1}) +
          request("POST", "/api/v1/goals", "rider", '{"pose":{"x":1e999,"y":2}}') +
          request("DELETE", "/api/v1/maps/99", "operator") + request("PATCH", "/api/v1/maps", "operator"))


def ws_message():
    messages = {
        "ping": {"op": "ping", "id": 1},
        "subscribe": {"op": "subscribe", "id": "s1", "topics": ["status", "pose", "map"],
                      "msg": {"throttle_ms": 200}},
        "subscribe_one": {"op": "subscribe", "topic": "local_costmap"},
        "unsubscribe": {"op": "unsubscribe", "id": 7, "topics": ["scan", "path"]},
        "bad_topic": {"op": "subscribe", "topic": "secrets"},
        "bad_throttle": {"op": "subscribe", "topic": "status", "msg": {"throttle_ms": -1}},
    }
    for name, m in messages.items():
        write("ws_message", name, json.dumps(m))


def worlds():
    for d, names in (("hw/sim/worlds", None), ("tests/e2e", None)):
        for name in sorted(os.listdir(os.path.join(ROOT, d))):
            if name.endswith(".json") and (d != "tests/e2e" or "world" in name):
                write("world", name[:-5], read(d, name))


def config(print_config):
    write("config", "autochaird", read("deploy", "debian", "autochaird.json"))
    write("config", "serial", '{"devices": {"camera": "openni2", "drive": "serial", '
                              '"serial": {"device": "/dev/autochair-drive"}}}\n')
    write("config", "openni2", '{"devices": {"camera": "openni2",\n'
                               '             "openni2": {"uri": "", "width": 640, "height": 480, "fps": 30,\n'
                               '                         "registration": true, "mirror": false,\n'
                               '                         "reconnect_s": 2.0, "frame_timeout_s": 1.0,\n'
                               '                         "min_range": 0.5, "max_range": 4.5}}}\n')
    write("config", "rnet", '{"devices": {"drive": "rnet",\n'
                            '             "rnet": {"interface": "can0", "joystick_device": 1, '
                            '"speed_cap_percent": 50}}}\n')
    if print_config:
        with open(print_config, "rb") as f:
            write("config", "defaults", f.read())


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--print-config", help="output of `autochaird --print-config`")
    args = p.parse_args()
    serial()
    yaml, p5 = map_import()
    http(yaml, p5)
    ws_message()
    worlds()
    config(args.print_config)


if __name__ == "__main__":
    main()

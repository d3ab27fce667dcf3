#!/usr/bin/env python3
"""Writes the hand-made track files of tests/track_files.rs (run from this folder).

One lap, counter-clockwise: a 300 m by 100 m rectangle with its corners rounded at
R 20 m, so 2*(260 + 60) + 2*pi*20 = 765.66 m, with a 3 m hill on the back straight.
Placed near Lusail (25.49 N, 51.45 E) by the same equirectangular projection the
studio uses. Nothing here is copied from a published file.
"""
import math, zipfile

R_EARTH = 6371008.8
LAT0, LON0 = 25.4900, 51.4500
A, B, R = 300.0, 100.0, 20.0
STRAIGHT_A, STRAIGHT_B, ARC = A - 2 * R, B - 2 * R, math.pi * R / 2
LENGTH = 2 * (STRAIGHT_A + STRAIGHT_B) + 4 * ARC


def point(s):
    """(east, north) at distance s along the lap."""
    s %= LENGTH
    pieces = [("s", STRAIGHT_A), ("a", ARC), ("s", STRAIGHT_B), ("a", ARC)] * 2
    x, y, h = 0.0, 0.0, 0.0
    for kind, L in pieces:
        d = min(s, L)
        if kind == "s":
            x1, y1 = x + d * math.cos(h), y + d * math.sin(h)
            h1 = h
        else:
            h1 = h + d / R
            x1 = x + R * (math.sin(h1) - math.sin(h))
            y1 = y - R * (math.cos(h1) - math.cos(h))
        if s <= L:
            x, y = x1, y1
            break
        x, y, h = x1, y1, h1
        s -= L
    return x, y


def elevation(s):
    """A 3 m hill over the back straight, 12 m elsewhere."""
    s0, half = LENGTH / 2 + STRAIGHT_A / 2, STRAIGHT_A / 2
    u = (s - s0) / half
    return 12.0 + (3.0 * 0.5 * (1 + math.cos(math.pi * u)) if abs(u) < 1 else 0.0)


def lat_lon(e, n):
    lat = LAT0 + math.degrees(n / R_EARTH)
    lon = LON0 + math.degrees(e / (R_EARTH * math.cos(math.radians(LAT0))))
    return lat, lon


def samples(step):
    k = math.ceil(LENGTH / step)
    out = []
    for i in range(k + 1):
        s = min(i * step, LENGTH)
        e, n = point(s) if s < LENGTH else point(0.0)
        out.append((s, e, n, elevation(s)))
    return out


# 1. The organisers' layout of another region: tab-separated, units in the header,
#    1 m points, distance in km, no final newline.
rows = samples(1.0)
lines = ["Id\tlatitude\tlongitude\taltitude (m)\tdistance (km)"]
for i, (s, e, n, z) in enumerate(rows):
    lat, lon = lat_lon(e, n)
    lines.append(f"{i + 1}\t{lat:.8f}\t{lon:.8f}\t{z:.3f}\t{s / 1000:.6f}")
open("lap_tab_km.tsv", "w", newline="").write("\n".join(lines))

# 2. The same after a spreadsheet re-saved it: comma-separated, units gone, a BOM, CRLF.
lines = ["Id,latitude,longitude,altitude,distance"] + [l.replace("\t", ",") for l in lines[1:]]
open("lap_no_units.csv", "w", newline="", encoding="utf-8-sig").write("\r\n".join(lines) + "\r\n")

# 3. OpenLAP's segment table as a team exports the Shape sheet.
shape = [("Straight", STRAIGHT_A, 0), ("Left", ARC, R), ("Straight", STRAIGHT_B, 0), ("Left", ARC, R)] * 2
with open("lap_openlap_shape.csv", "w", newline="") as f:
    f.write("Type,Section Length,Corner Radius\n")
    for t, L, r in shape:
        f.write(f"{t},{L:.6f},{r:g}\n")

# 4. A GPX lap drawn on a map: every 5 m, no <ele>, no times.
def gpx(body):
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            '<gpx version="1.1" creator="make_tracks.py" xmlns="http://www.topografix.com/GPX/1/1">\n'
            + body + "</gpx>\n")

pts = samples(5.0)
trk = "".join(f'  <trkpt lat="{lat_lon(e, n)[0]:.8f}" lon="{lat_lon(e, n)[1]:.8f}"/>\n' for _, e, n, _ in pts)
open("lap_no_ele.gpx", "w").write(gpx("<trk><name>drawn</name><trkseg>\n" + trk + "</trkseg></trk>\n"))

# 5. GPX 1.0 from a logger: <ele>, <time> in whole seconds (two points a second, so
#    each time twice), <speed> and <course> in every point.
body = "<trk><name>logged</name><trkseg>\n"
for i, (s, e, n, z) in enumerate(samples(4.0)):
    lat, lon = lat_lon(e, n)
    body += (f'  <trkpt lat="{lat:.8f}" lon="{lon:.8f}"><ele>{z:.1f}</ele>'
             f'<time>2025-03-01T10:{(i // 2) // 60:02d}:{(i // 2) % 60:02d}Z</time>'
             f'<course>{(i * 3) % 360:.1f}</course><speed>8.0</speed></trkpt>\n')
body += "</trkseg></trk>\n"
open("lap_gpx10_speed.gpx", "w").write(
    '<?xml version="1.0"?>\n<gpx version="1.0" creator="make_tracks.py" '
    'xmlns="http://www.topografix.com/GPX/1/0">\n' + body + "</gpx>\n")

# 6. A route (<rte>) rather than a track, every 5 m, with <ele>.
rte = "".join(f'  <rtept lat="{lat_lon(e, n)[0]:.8f}" lon="{lat_lon(e, n)[1]:.8f}"><ele>{z:.2f}</ele></rtept>\n'
              for _, e, n, z in samples(5.0))
open("lap_route.gpx", "w").write(gpx("<rte><name>planned</name>\n" + rte + "</rte>\n"))

print(f"lap length {LENGTH:.3f} m")


# 7. OpenLAP's OpenTRACK workbook (.xlsx): sheets Info, Shape, Elevation, Banking, written
#    here as plain Office Open XML with inline strings.
def cell(ref, v):
    if isinstance(v, str):
        return f'<c r="{ref}" t="inlineStr"><is><t>{v}</t></is></c>'
    return f'<c r="{ref}"><v>{v!r}</v></c>'


def sheet_xml(rows):
    out = []
    for i, row in enumerate(rows, start=1):
        cells = "".join(cell(f"{chr(65 + j)}{i}", v) for j, v in enumerate(row) if v is not None)
        out.append(f'<row r="{i}">{cells}</row>')
    return ('<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
            '<worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main">'
            f'<sheetData>{"".join(out)}</sheetData></worksheet>')


sheets = {
    "Info": [["Name", "Hand-made test lap"], ["Country", "none"], ["Configuration", "Closed"],
             ["Direction", "Forward"], ["Mirror", "Off"]],
    "Shape": [["Type", "Section Length", "Corner Radius"]] + [[t, L, float(r)] for t, L, r in shape],
    "Elevation": [["Point [m]", "Elevation [m]"], [0.0, 12.0], [382.832, 12.0], [512.832, 15.0],
                  [642.832, 12.0], [LENGTH, 12.0]],
    "Banking": [["Point [m]", "Banking [deg]"], [0.0, 0.0]],
}
ns = "http://schemas.openxmlformats.org/"
with zipfile.ZipFile("lap_openlap.xlsx", "w", zipfile.ZIP_DEFLATED) as z:
    names = list(sheets)
    z.writestr("[Content_Types].xml",
               '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
               '<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
               '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
               '<Default Extension="xml" ContentType="application/xml"/>'
               '<Override PartName="/xl/workbook.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.sheet.main+xml"/>'
               + "".join(f'<Override PartName="/xl/worksheets/sheet{i + 1}.xml" ContentType="application/vnd.openxmlformats-officedocument.spreadsheetml.worksheet+xml"/>'
                         for i in range(len(names)))
               + '</Types>')
    z.writestr("_rels/.rels",
               '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
               '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
               f'<Relationship Id="rId1" Type="{ns}officeDocument/2006/relationships/officeDocument" Target="xl/workbook.xml"/>'
               '</Relationships>')
    z.writestr("xl/workbook.xml",
               '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
               f'<workbook xmlns="{ns}spreadsheetml/2006/main" xmlns:r="{ns}officeDocument/2006/relationships"><sheets>'
               + "".join(f'<sheet name="{n}" sheetId="{i + 1}" r:id="rId{i + 1}"/>' for i, n in enumerate(names))
               + '</sheets></workbook>')
    z.writestr("xl/_rels/workbook.xml.rels",
               '<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\n'
               '<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
               + "".join(f'<Relationship Id="rId{i + 1}" Type="{ns}officeDocument/2006/relationships/worksheet" Target="worksheets/sheet{i + 1}.xml"/>'
                         for i in range(len(names)))
               + '</Relationships>')
    for i, n in enumerate(names):
        z.writestr(f"xl/worksheets/sheet{i + 1}.xml", sheet_xml(sheets[n]))

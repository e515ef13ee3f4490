"""Tests of isocast-render's scene options and outputs, run by meson:

    cli_test.py PATH/TO/isocast-render CASE

Each case runs the program on a small generated volume and checks what the
options should change: the frame plan and scene that --json reads back from
the renderer, and the written files (sizes, and contents against closed-form
geometry where there is one).
"""
import json
import math
import os
import shutil
import stat
import struct
import subprocess
import sys
import tempfile

import pngread

EXE = None
CASES = {}


def case(fn):
    CASES[fn.__name__.replace('_', '-')] = fn
    return fn


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def run(args, status=0):
    proc = subprocess.run([EXE] + args, capture_output=True, text=True, timeout=120)
    check(proc.returncode >= 0, '%s: killed by signal %d' % (' '.join(args), -proc.returncode))
    check(proc.returncode == status, '%s: exit status %d, wanted %d\n%s' %
          (' '.join(args), proc.returncode, status, proc.stderr))
    return proc


def render(args):
    """Runs with --json and returns the report."""
    return json.loads(run(args + ['--json', '--threads', '2']).stdout)


def raw(path, kind):
    with open(path, 'rb') as f:
        data = f.read()
    return list(struct.unpack('<%d%s' % (len(data) // 4, kind), data))


def close(a, b, tol=1e-6):
    """Numbers or lists of numbers equal within tol (the renderer holds floats)."""
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(close(x, y, tol) for x, y in zip(a, b))
    return abs(a - b) <= tol


def pixels(path):
    img = pngread.read(path)
    return [img.pixel(x, y) for y in range(img.height) for x in range(img.width)]


BASE = ['trace', 'normals', 'shade']

# ---- isosurfaces --------------------------------------------------------------
SPHERE = ['--gen', 'sphere', '--gen-size', '24', '--size', '32x32']


@case
def iso_single(d):
    """One --iso is today's single isovalue: the short base path, the same
    image as the volume's default isovalue when it is that value."""
    a = render(SPHERE + ['-o', d + '/default.png'])
    b = render(SPHERE + ['--iso', '0', '-o', d + '/iso0.png'])
    c = render(SPHERE + ['--iso', '4.5', '-o', d + '/iso45.png', '--mask-png', d + '/m45.png'])
    r = render(SPHERE + ['--iso', '0:#ff0000', '-o', d + '/red.png', '--mask-png', d + '/m0.png'])
    check(a['volume']['suggested_isovalue'] == 0, 'the sphere generator suggests 0')
    for rep in (a, b, c, r):
        check(rep['plan']['stages'] == BASE, 'plan %s is not the base path' % rep['plan']['stages'])
        check(rep['plan']['num_isosurfaces'] == 1, 'one isosurface')
        check(rep['scene']['isosurfaces'] == [], 'a single --iso does not use the list')
    check(b['scene']['isovalue'] == 0 and c['scene']['isovalue'] == 4.5, 'isovalue read back')
    check(pixels(d + '/default.png') == pixels(d + '/iso0.png'), '--iso 0 differs from the default')
    # a higher isovalue of R - |p - c| is a smaller sphere
    hits45 = sum(p[0] == 255 for p in pixels(d + '/m45.png'))
    hits0 = sum(p[0] == 255 for p in pixels(d + '/m0.png'))
    check(0 < hits45 < hits0, 'hits at iso 4.5 (%d) not fewer than at 0 (%d)' % (hits45, hits0))
    # the colour goes to SURFACE_COLOR: shaded red, no green or blue
    check(r['scene']['surface_color'] == [1, 0, 0], 'surface colour read back')
    centre = pngread.read(d + '/red.png').pixel(16, 16)
    check(centre[0] > 100 and centre[1] == 0 and centre[2] == 0 and centre[3] == 255,
          'centre pixel %s is not red' % (centre,))


# Nested spheres 48^3: isovalue c is the sphere of radius (1 - c) * 23.5
# around (23.5, 23.5, 23.5).  An orthographic view down -z, 50 units tall,
# 100 pixels: pixel (px, py) looks along x = 23.5 + (px + 0.5) / 2 - 25.
C, R = 23.5, 23.5
NESTED_VIEW = ['--gen', 'nested', '--gen-size', '48', '--eye', '23.5,23.5,80', '--target', '23.5,23.5,23.5',
               '--up', '0,1,0', '--ortho', '50', '--size', '100x100']


def rho(i):
    px, py = i % 100, i // 100
    sx, sy = (px + 0.5) / 2.0 - 25.0, 25.0 - (py + 0.5) / 2.0
    return math.hypot(sx, sy)


@case
def surface_ids(d):
    """Two nested spheres cut open by a clip plane through their centre:
    the surface-id raw holds the inner sphere's id inside its radius, the
    outer's in the ring, -1 outside; the other channels agree."""
    out = {k: d + '/' + k for k in ('surface', 'normal', 'position', 'depth', 'cell')}
    rep = render(NESTED_VIEW + ['--iso', '0.3:1,0,0', '--iso', '0.6:#0000ff', '--clip', '0,0,-1,23.5',
                                '-o', d + '/c.png', '--mask-png', d + '/mask.png',
                                '--surface-raw', out['surface'], '--normal-raw', out['normal'],
                                '--position-raw', out['position'], '--depth-raw', out['depth'],
                                '--cell-raw', out['cell']])
    plan = rep['plan']
    check(plan['stages'] == ['trace', 'multi_iso', 'clip', 'normals', 'shade'], 'plan %s' % plan['stages'])
    check(plan['num_isosurfaces'] == 2 and plan['num_clip_planes'] == 1, 'plan counts')
    check(rep['scene']['clip_cap'] == 0, 'a plain --clip is open')
    check(rep['scene']['clip_planes'] == [[0, 0, -1, 23.5]], 'clip plane echoed')
    check([s['value'] for s in rep['scene']['isosurfaces']] == [0.3, 0.6], 'isosurface list')
    check(rep['scene']['isosurfaces'][1]['color'] == [0, 0, 1], '#0000ff read as 0,0,1')
    sizes = {'surface': 4, 'normal': 12, 'position': 12, 'depth': 4, 'cell': 4}
    for k, n in sizes.items():
        check(os.path.getsize(out[k]) == n * 100 * 100, '%s raw has %d bytes' % (k, os.path.getsize(out[k])))
    ids, nrm, pos = raw(out['surface'], 'i'), raw(out['normal'], 'f'), raw(out['position'], 'f')
    depth, cell = raw(out['depth'], 'f'), raw(out['cell'], 'I')
    mask = pixels(d + '/mask.png')
    radius = [(1 - 0.3) * R, (1 - 0.6) * R]
    counts = {-1: 0, 0: 0, 1: 0}
    for i in range(100 * 100):
        r = rho(i)
        want = 1 if r < radius[1] - 1 else 0 if radius[1] + 1 < r < radius[0] - 1 else -1 if r > radius[0] + 1 else None
        if want is not None:
            check(ids[i] == want, 'pixel %d (rho %.2f): surface %d, wanted %d' % (i, r, ids[i], want))
            counts[want] += 1
        hit = ids[i] != -1
        check(mask[i][0] == (255 if hit else 0), 'mask disagrees with the surface ids at %d' % i)
        check((depth[i] != math.inf) == hit and (cell[i] != 0xFFFFFFFF) == hit, 'depth/cell at %d' % i)
        n, p = nrm[3 * i:3 * i + 3], pos[3 * i:3 * i + 3]
        if hit:
            check(abs(math.sqrt(sum(v * v for v in n)) - 1) < 1e-3, 'normal at %d not unit' % i)
            check(p[2] <= C + 1e-3, 'hit at %d above the clip plane' % i)
            dist = math.sqrt(sum((v - C) ** 2 for v in p))
            check(abs(dist - radius[ids[i]]) < 0.3, 'hit at %d is %.3f from the centre' % (i, dist))
        else:
            check(n == [0, 0, 0] and p == [0, 0, 0], 'a miss has no normal or position')
    check(min(counts.values()) > 300, 'region sizes %s' % counts)


@case
def clip_capped(d):
    """:capped turns the cut faces on: the hits inside the outer sphere lie
    on the clip plane."""
    rep = render(NESTED_VIEW + ['--iso', '0.3', '--iso', '0.6', '--clip', '0,0,-1,23.5:capped',
                                '-o', d + '/c.png', '--position-raw', d + '/p', '--mask-png', d + '/m.png'])
    check('cap' in rep['plan']['stages'] and rep['scene']['clip_cap'] == 1, 'capped plan')
    pos, mask = raw(d + '/p', 'f'), pixels(d + '/m.png')
    on_plane = 0
    for i in range(100 * 100):
        if rho(i) < (1 - 0.3) * R - 1:
            check(mask[i][0] == 255 and abs(pos[3 * i + 2] - C) < 1e-3, 'pixel %d is not on the cap' % i)
            on_plane += 1
    check(on_plane > 1000, 'cap pixels: %d' % on_plane)


@case
def clip_box(d):
    """--clip-box keeps only the box: every hit inside it."""
    rep = render(NESTED_VIEW + ['--iso', '0.3', '--clip-box', '10,10,0,30,40,47', '-o', d + '/c.png',
                                '--position-raw', d + '/p', '--mask-png', d + '/m.png'])
    check('clip' in rep['plan']['stages'] and 'cap' not in rep['plan']['stages'], 'plan %s' % rep['plan']['stages'])
    check(rep['scene']['clip_box'] == 1 and rep['scene']['clip_box_min'] == [10, 10, 0] and
          rep['scene']['clip_box_max'] == [30, 40, 47], 'clip box read back')
    pos, mask = raw(d + '/p', 'f'), pixels(d + '/m.png')
    hits = 0
    for i in range(100 * 100):
        if mask[i][0]:
            x, y = pos[3 * i], pos[3 * i + 1]
            check(10 - 1e-3 <= x <= 30 + 1e-3 and 10 - 1e-3 <= y <= 40 + 1e-3, 'hit %d outside the box' % i)
            hits += 1
    check(hits > 500, 'hits in the box: %d' % hits)


@case
def translucent(d):
    """OPACITY < 1 composites layers: the centre ray shows 0.4 red over
    0.6 blue; --max-layers 1 keeps only the first layer."""
    iso = ['--iso', '0.3:1,0,0:0.4', '--iso', '0.7:0,0,1', '--ambient', '0']
    rep = render(NESTED_VIEW + iso + ['-o', d + '/c.png'])
    check(rep['plan']['stages'] == ['trace', 'multi_iso', 'layers', 'normals', 'shade'], 'plan %s' % rep['plan']['stages'])
    check(rep['plan']['max_layers'] == 4 and close(rep['scene']['isosurfaces'][0]['opacity'], 0.4), 'layers')
    r, g, b, a = pngread.read(d + '/c.png').pixel(50, 50)
    check(abs(r - 102) <= 3 and g <= 2 and abs(b - 153) <= 3 and a >= 254, 'centre %s' % ((r, g, b, a),))
    one = render(NESTED_VIEW + iso + ['--max-layers', '1', '-o', d + '/one.png'])
    check('layers' not in one['plan']['stages'] and one['scene']['max_layers'] == 1, 'max-layers 1 plan')
    check(pngread.read(d + '/one.png').pixel(50, 50)[2] <= 2, 'one layer shows no blue')
    # a single translucent --iso goes through the list too
    single = render(NESTED_VIEW + ['--iso', '0.3::0.5', '-o', d + '/s.png'])
    check(close(single['scene']['isosurfaces'][0]['opacity'], 0.5) and 'layers' in single['plan']['stages'],
          'single translucent isosurface')


# ---- lights and effects ---------------------------------------------------------
TORUS = ['--gen', 'torus', '--gen-size', '32', '--size', '48x48', '--view', '70,30']


def image_of(d, name, args):
    rep = render(TORUS + args + ['-o', '%s/%s.png' % (d, name)])
    return rep, pixels('%s/%s.png' % (d, name))


@case
def lights(d):
    base, img0 = image_of(d, 'base', [])
    check(base['plan']['stages'] == BASE and base['plan']['num_lights'] == 1, 'default: one headlight')
    rep, img = image_of(d, 'dir', ['--light', '0.3,0.2,-1'])
    check('lights' in rep['plan']['stages'] and rep['plan']['num_lights'] == 2, 'light + headlight')
    check([l['type'] for l in rep['scene']['lights']] == ['directional', 'headlight'], 'light list')
    check(rep['scene']['lights'][1]['color'] == [1, 1, 1], 'the kept headlight has intensity 1,1,1')
    check(img != img0, 'a directional light changes the image')
    rep, img1 = image_of(d, 'off', ['--light', '0.3,0.2,-1', '--headlight', 'off'])
    check(rep['plan']['num_lights'] == 1 and rep['scene']['lights'][0]['type'] == 'directional', 'headlight off')
    check(img1 != img, 'dropping the headlight changes the image')
    rep, img2 = image_of(d, 'shadow', ['--light', '0.3,0.2,-1:shadows:0.8,0.8,0.8', '--headlight', '#333333'])
    plan = rep['plan']
    check('shadows' in plan['stages'] and plan['num_shadow_lights'] == 1 and plan['secondary_rays_per_hit'] == 1,
          'shadow plan %s' % plan)
    check(close(rep['scene']['lights'][0]['color'], [0.8, 0.8, 0.8]) and rep['scene']['lights'][0]['shadows'] == 1,
          'light colour and shadows echoed')
    check(abs(rep['scene']['lights'][1]['color'][0] - 0x33 / 255) < 1e-6, 'headlight #333333')
    _, img3 = image_of(d, 'noshadow', ['--light', '0.3,0.2,-1:0.8,0.8,0.8', '--headlight', '#333333'])
    check(img2 != img3, 'shadows change the image')
    # shadows only darken
    check(all(a[c] <= b[c] for a, b in zip(img2, img3) for c in range(3)), 'a shadow brightened a pixel')
    rep, img4 = image_of(d, 'point', ['--point-light', '15.5,15.5,60:shadows', '--headlight', 'off'])
    check(rep['scene']['lights'][0]['type'] == 'point' and rep['scene']['lights'][0]['vector'] == [15.5, 15.5, 60],
          'point light echoed')
    check(rep['plan']['num_lights'] == 1 and rep['plan']['num_shadow_lights'] == 1, 'point light plan')
    check(img4 != img0, 'a point light changes the image')


@case
def effects(d):
    _, img0 = image_of(d, 'base', [])
    rep, img = image_of(d, 'spec', ['--specular', '0.8', '--shininess', '16'])
    check('specular' in rep['plan']['stages'], 'specular stage')
    check(close(rep['scene']['specular'], 0.8) and rep['scene']['shininess'] == 16, 'specular read back')
    check(img != img0, 'specular changes the image')
    _, img_s = image_of(d, 'spec2', ['--specular', '0.8', '--shininess', '200'])
    check(img_s != img, 'shininess changes the image')
    rep, img = image_of(d, 'ao', ['--ao', '6', '--ao-radius', '3', '--ao-seed', '7'])
    plan = rep['plan']
    check('ao' in plan['stages'] and plan['ao_samples'] == 6 and plan['secondary_rays_per_hit'] == 6, 'AO plan')
    check(rep['scene']['ao_radius'] == 3 and rep['scene']['ao_seed'] == 7, 'AO read back')
    check(img != img0, 'AO changes the image')
    check(all(a[c] <= b[c] for a, b in zip(img, img0) for c in range(3)), 'AO brightened a pixel')
    rep, img = image_of(d, 'amb', ['--ambient', '0.5'])
    check(rep['scene']['ambient'] == 0.5 and rep['plan']['stages'] == BASE, 'ambient read back')
    check(sum(p[0] for p in img) > sum(p[0] for p in img0), 'more ambient is brighter')
    rep, img = image_of(d, 'fog', ['--fog', '10,60,#ff0000'])
    check('fog' in rep['plan']['stages'] and rep['scene']['fog_start'] == 10 and rep['scene']['fog_end'] == 60,
          'fog read back')
    check(rep['scene']['fog_color'] == [1, 0, 0], 'fog colour')
    check(img != img0 and sum(p[0] - p[1] for p in img) > sum(p[0] - p[1] for p in img0), 'red fog reddens')
    rep, _ = image_of(d, 'fog2', ['--fog', '10,60,0,0.5,1'])
    check(close(rep['scene']['fog_color'], [0, 0.5, 1]), 'fog colour as R,G,B')


@case
def background(d):
    rep, img = image_of(d, 'flat', ['--background', '0.2,0.4,0.6'])
    check(close(rep['scene']['background'], [0.2, 0.4, 0.6]) and rep['plan']['stages'] == BASE, 'flat background')
    check(img[0] == (51, 102, 153, 0), 'corner %s: the background colour with alpha 0' % (img[0],))
    rep, img = image_of(d, 'grad', ['--background', '#ff0000:0,0,1'])
    check('gradient' in rep['plan']['stages'] and rep['scene']['background_gradient'] == 1, 'gradient plan')
    check(rep['scene']['background_bottom'] == [0, 0, 1], 'bottom colour')
    top, bottom = img[0], img[47 * 48]
    check(top[3] == 255 and bottom[3] == 255, 'a gradient is opaque')
    check(top[0] > 200 and top[2] < 55 and bottom[2] > 200 and bottom[0] < 55, 'top %s bottom %s' % (top, bottom))


# ---- errors ---------------------------------------------------------------------------
USAGE_ERRORS = [
    (['--iso', '0.5:2,0,0'], '--iso'),
    (['--iso', '0.5:#12345'], '--iso'),
    (['--iso', 'x'], '--iso'),
    (['--iso', '0.5::0'], '--iso: opacity'),
    (['--iso', '0.5::1.5'], '--iso: opacity'),
    (['--iso', '1'] * 9, '--iso: at most 8'),
    (['--light', '0,0,0'], '--light'),
    (['--light', '1,0,0:shadow'], '--light'),
    (['--light', '1,0'], '--light'),
    (['--point-light', '1,2'], '--point-light'),
    (['--light', '1,0,0'] * 8, 'at most 8 lights'),
    (['--headlight', 'maybe'], '--headlight'),
    (['--headlight', 'off'], '--headlight off'),
    (['--ambient', '2'], '--ambient'),
    (['--specular', '-1'], '--specular'),
    (['--shininess', '0.5'], '--shininess'),
    (['--ao', '300'], '--ao'),
    (['--ao-radius', '0'], '--ao-radius'),
    (['--ao-seed', '-1'], '--ao-seed'),
    (['--max-layers', '0'], '--max-layers'),
    (['--clip', '1,0,0'], '--clip'),
    (['--clip', '0,0,0,1'], '--clip'),
    (['--clip', '1,0,0,1:open'], '--clip'),
    (['--clip', '1,0,0,1'] * 7, '--clip: at most 6'),
    (['--clip', '1,0,0,1:capped', '--clip', '0,1,0,1'], 'caps all cuts or none'),
    (['--clip-box', '0,0,0,1,1'], '--clip-box'),
    (['--clip-box', '1,0,0,0,1,1'], '--clip-box'),
    (['--fog', '10,5'], '--fog'),
    (['--fog', '1,5,0.5,0.5'], '--fog'),
    (['--fog', '1,5,2,0,0'], '--fog'),
    (['--background', '1,1'], '--background'),
    (['--background', '0,0,0:1,1,2'], '--background'),
    (['-o', 'a.png', '--mask-png', 'a.png'], '--mask-png'),
]


@case
def usage_errors(d):
    """Every malformed scene or output option is a usage error (exit 2) whose
    message names the option; nothing is written."""
    for args, name in USAGE_ERRORS:
        proc = run(['--gen', 'sphere', '--gen-size', '8', '--size', '8x8', '-o', d + '/x.png'] + args, status=2)
        check(name in proc.stderr, '%s: message does not name %s:\n%s' % (args, name, proc.stderr))
    check(os.listdir(d) == [], 'a usage error wrote %s' % os.listdir(d))


@case
def help_lists_options(d):
    out = run(['--help']).stdout
    for word in ['--iso V[:COLOUR[:OPACITY]]', '--light X,Y,Z[:shadows][:COLOUR]', '--point-light',
                 '--headlight on|off|COLOUR', '--ao N', '--ao-radius', '--specular', '--shininess',
                 '--clip NX,NY,NZ,D[:capped]', '--clip-box', '--fog START,END[,COLOUR]',
                 '--background COLOUR[:BOTTOM]', '--max-layers', '--normal-raw', '--position-raw',
                 '--surface-raw', '--cell-raw', '--mask-png', 'little-endian', '#rrggbb']:
        check(word in out, '--help does not mention %s' % word)


# ---- all-or-nothing outputs --------------------------------------------------------------
SMALL = ['--gen', 'sphere', '--gen-size', '16', '--size', '16x12', '--threads', '2']


def leftovers(d):
    return [f for f in os.listdir(d) if '.tmp' in f]


@case
def outputs_all_or_nothing(d):
    colour = d + '/c.png'
    # a later output that cannot be created: the colour PNG must not appear
    proc = run(SMALL + ['-o', colour, '--depth-png', d + '/d.png', '--depth-raw', d + '/no/such/dir/d.f32'], status=1)
    check('d.f32' in proc.stderr, 'the message names the failing output:\n' + proc.stderr)
    check(os.listdir(d) == [], 'files left behind: %s' % os.listdir(d))
    # existing targets stay as they were
    for name in ('c.png', 'd.png'):
        with open(d + '/' + name, 'w') as f:
            f.write('old ' + name)
    run(SMALL + ['-o', colour, '--depth-png', d + '/d.png', '--surface-raw', d + '/no/s.i32'], status=1)
    for name in ('c.png', 'd.png'):
        with open(d + '/' + name) as f:
            check(f.read() == 'old ' + name, '%s was touched by a failed run' % name)
    check(leftovers(d) == [], 'temporaries left: %s' % leftovers(d))
    # a write that fails part-way (a full device)
    if os.path.exists('/dev/full') and os.access('/dev/full', os.W_OK):
        os.remove(colour)
        run(SMALL + ['-o', colour, '--depth-raw', '/dev/full'], status=1)
        run(SMALL + ['-o', colour, '--mask-png', '/dev/full'], status=1)
        check(not os.path.exists(colour), 'the colour PNG was created although /dev/full failed')
        check(leftovers(d) == [], 'temporaries left: %s' % leftovers(d))
    else:
        print('(no writable /dev/full: skipped that part)')
    # success replaces the targets, with the mode of a new file
    old = os.umask(0o027)
    try:
        run(SMALL + ['-o', colour, '--depth-png', d + '/d.png', '--depth-raw', d + '/d.f32', '--mask-png', d + '/m.png'])
    finally:
        os.umask(old)
    check(pngread.read(colour).width == 16 and pngread.read(d + '/d.png').depth == 16, 'outputs replaced')
    check(os.path.getsize(d + '/d.f32') == 4 * 16 * 12, 'depth raw size')
    for name in ('c.png', 'd.png', 'd.f32', 'm.png'):
        mode = stat.S_IMODE(os.stat(d + '/' + name).st_mode)
        check(mode == 0o640, '%s has mode %o, wanted 640 (0666 & ~umask 027)' % (name, mode))
    check(leftovers(d) == [], 'temporaries left: %s' % leftovers(d))


@case
def wrapper_selftest(d):
    """expect_exit.py (used by render-bad-option) fails for a wrong status,
    a signal or a wrong message, and passes only for the exact one."""
    here = os.path.dirname(os.path.abspath(__file__))
    wrapper = [sys.executable, os.path.join(here, 'expect_exit.py')]
    sh = shutil.which('sh')
    cases = [(['2', 'boom', sh, '-c', 'echo boom >&2; exit 2'], 0),
             (['2', 'boom', sh, '-c', 'echo boom >&2; exit 1'], 1),
             (['2', 'boom', sh, '-c', 'echo boom >&2; kill -SEGV $$'], 1),
             (['2', 'boom', sh, '-c', 'echo bang >&2; exit 2'], 1),
             (['2', 'boom', d + '/no-such-program'], 1)]
    for args, want in cases:
        got = subprocess.run(wrapper + args, capture_output=True).returncode
        check(got == want, 'expect_exit.py %s exited %d, wanted %d' % (args, got, want))


def main(argv):
    global EXE
    if len(argv) != 3 or argv[2] not in CASES:
        print('usage: cli_test.py ISOCAST_RENDER CASE, CASE one of: ' + ' '.join(sorted(CASES)))
        return 1
    EXE = os.path.abspath(argv[1])
    d = tempfile.mkdtemp(prefix='isocast-cli-')
    try:
        CASES[argv[2]](d)
    except Failure as e:
        print('FAIL: %s' % e)
        return 1
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print('ok')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))

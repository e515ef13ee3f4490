"""isocast-viewer under a virtual X server, driven by a script of
synthetic input events (--script), checked through its own screenshots
and its --verbose log.

    viewer_test.py PATH/TO/isocast-viewer         the test (exit 77: skipped)
    viewer_test.py PATH/TO/isocast-viewer --readme OUT.png
                                                  the README's screenshot

The viewer draws with SDL's software renderer, so no GPU is needed: Xvfb
is the whole display.
"""
import os
import re
import select
import shutil
import subprocess
import sys
import tempfile

import pngread

SKIP = 77
HERE = os.path.dirname(os.path.abspath(__file__))
W, H = 320, 240
TEST_ARGS = ['--gen', 'ml', '--gen-size', '48', '--size', '%dx%d' % (W, H), '--threads', '2']
# The CT scene of examples/ct_scene.c, through the command line.
README_ARGS = ['--gen', 'phantom', '--gen-size', '160', '--seed', '1', '--size', '640x480',
               '--view', '72,-110', '--zoom', '1.45',
               '--iso', '500:0.98,0.70,0.58:0.35', '--iso', '1500:0.97,0.95,0.88',
               '--light', '0.40,0.60,-0.69:shadows:0.95,0.92,0.85', '--headlight', '0.30,0.32,0.36',
               '--clip', '0.25,0.40,-0.88,54.66:capped', '--specular', '0.25', '--ambient', '0.15',
               '--background', '0.20,0.23,0.30:0.02,0.02,0.04']


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


def start_xvfb():
    """An Xvfb on a free display (it picks the number); returns (process, ':N')."""
    rfd, wfd = os.pipe()
    proc = subprocess.Popen(['Xvfb', '-displayfd', str(wfd), '-screen', '0', '1024x768x24', '-nolisten', 'tcp'],
                            pass_fds=(wfd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(wfd)
    number = b''
    while not number.endswith(b'\n'):
        ready, _, _ = select.select([rfd], [], [], 15)
        chunk = os.read(rfd, 16) if ready else b''
        if not chunk:
            proc.kill()
            os.close(rfd)
            raise Failure('Xvfb did not start')
        number += chunk
    os.close(rfd)
    return proc, ':' + number.decode().strip()


def run_viewer(exe, args, script, workdir):
    xvfb, display = start_xvfb()
    env = dict(os.environ, DISPLAY=display, SDL_VIDEODRIVER='x11', SDL_RENDER_DRIVER='software')
    env.pop('WAYLAND_DISPLAY', None)
    # Under AddressSanitizer: SDL 2's X11 video setup leaks 1272 bytes in
    # libdbus and X11 modules it unloads at SDL_Quit (a ten-line SDL program
    # shows the same report), so leak checking is off for the viewer; every
    # other ASan and UBSan check stays on.
    env['ASAN_OPTIONS'] = ':'.join(filter(None, [env.get('ASAN_OPTIONS'), 'detect_leaks=0']))
    try:
        proc = subprocess.run([exe] + args + ['--script', script, '--verbose',
                                              '--screenshot', os.path.join(workdir, 'shot-%03d.png')],
                              capture_output=True, text=True, timeout=90, env=env, cwd=workdir)
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)
    check(proc.returncode == 0, 'viewer exit status %d\nstdout:\n%s\nstderr:\n%s' %
          (proc.returncode, proc.stdout, proc.stderr))
    return proc.stdout.splitlines()


def shots(log):
    return [line.split()[1] for line in log if line.startswith('screenshot ')]


def image(path):
    img = pngread.read(path)
    check((img.width, img.height) == (W, H), '%s is %dx%d' % (path, img.width, img.height))
    return img


def is_background(p):
    return p[:3] == (0, 0, 0)


def test(exe):
    d = tempfile.mkdtemp(prefix='isocast-viewer-')
    try:
        log = run_viewer(exe, TEST_ARGS, os.path.join(HERE, 'viewer.script'), d)
        paths = shots(log)
        check(len(paths) == 9, 'wanted 9 screenshots, the log has %d:\n%s' % (len(paths), '\n'.join(log)))
        check([os.path.basename(p) for p in paths] == ['shot-%03d.png' % i for i in range(1, 10)],
              'screenshot names %s' % paths)
        img = [image(p) for p in paths]
        pix = [[im.pixel(x, y) for y in range(H) for x in range(W)] for im in img]

        # 1: the surface is drawn: foreground in the centre, background at the corners
        centre = [img[0].pixel(x, y) for x in range(W // 2 - 4, W // 2 + 5) for y in range(H // 2 - 4, H // 2 + 5)]
        check(sum(not is_background(p) for p in centre) >= 60, 'the centre of shot 1 is mostly background')
        for cx, cy in ((0, 0), (W - 5, 0), (0, H - 5), (W - 5, H - 5)):
            corner = [img[0].pixel(x, y) for x in range(cx, cx + 5) for y in range(cy, cy + 5)]
            check(all(is_background(p) for p in corner), 'a corner of shot 1 is not background')
        # 2: the isovalue key changes the image; 3: the orbit does
        check(pix[1] != pix[0], 'PageUp did not change the image')
        check(pix[2] != pix[1], 'the orbit drag did not change the image')
        # 4: after the cancelled frame the same view renders the same image
        check(pix[3] == pix[2], 'the view after the cancelled frame differs from before it')
        # 5-8: AO, shadows, the translucent isosurface, the clip plane each change it
        for k, what in ((4, 'AO'), (5, 'shadows'), (6, 'the translucent isosurface'), (7, 'the clip plane')):
            check(pix[k] != pix[2], '%s did not change the image' % what)
        dark = sum(a[c] < b[c] for a, b in zip(pix[4], pix[2]) for c in range(3))
        check(dark > 100 and all(a[c] <= b[c] for a, b in zip(pix[4], pix[2]) for c in range(3)),
              'AO must only darken')

        # the log: previews during the drag, the refinement after it, a cancelled full frame
        frames = [l.split() for l in log if l.startswith('frame ')]
        text = '\n'.join(log)
        i2, i3 = log.index('screenshot %s %dx%d' % (paths[1], W, H)), log.index('screenshot %s %dx%d' % (paths[2], W, H))
        drag = [l.split() for l in log[i2:i3] if l.startswith('frame ')]
        previews = [f for f in drag if f[2] == '%dx%d' % (W // 4, H // 4) and f[5] == 'done']
        # (the last motion's preview always completes: nothing comes to cancel it)
        check(len(previews) >= 1, 'no preview frame during the drag:\n' + text)
        check(drag[-1][2] == '%dx%d' % (W, H) and drag[-1][5] == 'done', 'the drag did not end in a full frame')
        cancelled = [f for f in frames if f[5] == 'cancelled']
        check(any(f[2] == '%dx%d' % (W, H) for f in cancelled), 'no full-resolution frame was cancelled:\n' + text)
        asked = set(l.split()[1] for l in log if l.startswith('cancel '))
        check(all(f[1] in asked for f in cancelled), 'a frame was cancelled that was not asked to be')
        check(all(f[5] in ('done', 'cancelled') for f in frames), 'a frame failed:\n' + text)

        # the title: frame time, isovalue, accuracy level, mode
        titles = [l[len('title '):] for l in log if l.startswith('title ')]
        pattern = r'^isocast-viewer - [0-9.]+ ms - iso [-0-9.e]+ - (fast|balanced|exact) - (standard|hybrid) - \d+x\d+'
        check(titles and all(re.match(pattern, t) for t in titles), 'titles:\n' + '\n'.join(titles))
        check(any('iso 0.5 ' in t for t in titles) and any(re.search(r'iso 0\.6', t) for t in titles),
              'the isovalue 0.5 -> 0.6 is not in the titles')
        check(' - exact - standard - ' in titles[-1], 'the last title is %r' % titles[-1])
        check(any('(preview)' in t for t in titles), 'no title says preview')
        print('ok: %d frames, %d previews during the drag, %d cancelled; shots in %s' %
              (len(frames), len(previews), len(cancelled), d))
    finally:
        if os.environ.get('ISOCAST_KEEP_SHOTS') is None:
            shutil.rmtree(d, ignore_errors=True)


def readme(exe, out):
    d = tempfile.mkdtemp(prefix='isocast-viewer-')
    try:
        log = run_viewer(exe, README_ARGS, os.path.join(HERE, 'readme.script'), d)
        paths = shots(log)
        check(len(paths) == 1, 'wanted one screenshot:\n' + '\n'.join(log))
        shutil.copyfile(paths[0], out)
        print('wrote %s: %s %s' % (out, os.path.basename(exe), ' '.join(README_ARGS)))
    finally:
        shutil.rmtree(d, ignore_errors=True)


def usage(exe):
    """Bad viewer options and scripts are usage errors (exit 2) naming the
    option or the script line; they need no display."""
    d = tempfile.mkdtemp(prefix='isocast-viewer-')
    try:
        bad = os.path.join(d, 'bad.script')
        with open(bad, 'w') as f:
            f.write('0 idle\n# fine\n10 key NoSuchKey\n')
        back = os.path.join(d, 'back.script')
        with open(back, 'w') as f:
            f.write('10 idle\n5 key q\n')
        for args, message in ((['--preview', '3'], '--preview'), (['--screenshot', 'a%s.png'], '--screenshot'),
                              (['--screenshot', 'a%d%d.png'], '--screenshot'), (['--refine-ms', '-1'], '--refine-ms'),
                              (['--iso', '0.5:red'], '--iso'), (['--json'], "unknown option '--json'"),
                              (['--script', bad], 'bad.script:3: unknown key name'),
                              (['--script', back], 'back.script:2: times must not decrease'),
                              (['--script', os.path.join(d, 'none')], 'cannot read')):
            proc = subprocess.run([exe, '--gen', 'sphere', '--gen-size', '8'] + args, capture_output=True,
                                  text=True, timeout=30, env=dict(os.environ, DISPLAY=':9999'))
            check(proc.returncode == 2, '%s: exit status %d, wanted 2\n%s' % (args, proc.returncode, proc.stderr))
            check(message in proc.stderr, '%s: the message does not say %r:\n%s' % (args, message, proc.stderr))
        out = subprocess.run([exe, '--help'], capture_output=True, text=True, timeout=30).stdout
        for word in ('--script FILE', '--preview', 'Page Up/Page Down', 'screenshot', '--iso V[:COLOUR[:OPACITY]]'):
            check(word in out, '--help does not mention %r' % word)
    finally:
        shutil.rmtree(d, ignore_errors=True)


def main(argv):
    if len(argv) not in (2, 4) or (len(argv) == 4 and argv[2] != '--readme'):
        print(__doc__)
        return 1
    exe = argv[1]
    if not exe or not os.path.exists(exe):
        print('SKIP: isocast-viewer was not built (SDL2 not found)')
        return SKIP
    try:
        usage(os.path.abspath(exe))
        if shutil.which('Xvfb') is None:
            print('SKIP: Xvfb is not installed (the usage checks passed)')
            return SKIP
        if len(argv) == 4:
            readme(os.path.abspath(exe), argv[3])
        else:
            test(os.path.abspath(exe))
    except (Failure, subprocess.TimeoutExpired) as e:
        print('FAIL: %s' % e)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))

/* viewer_script.c - see viewer_script.h. */
#include "viewer_script.h"
#include "tool_options.h"

#include <SDL.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int script_error(const char *path, int line, const char *why, const char *text)
{
    fprintf(stderr, "%s: %s:%d: %s: '%s'\n", tool_program_name(), path, line, why, text);
    return -1;
}

static int parse_button(const char *s)
{
    if (strcmp(s, "left") == 0) return SDL_BUTTON_LEFT;
    if (strcmp(s, "middle") == 0) return SDL_BUTTON_MIDDLE;
    if (strcmp(s, "right") == 0) return SDL_BUTTON_RIGHT;
    return 0;
}

/* One line (comment stripped) into a step; 1 when blank, -1 on an error. */
static int parse_line(char *text, script_step *st, const char **why)
{
    char action[32], arg[64];
    int used = 0, n;
    double t;
    while (*text == ' ' || *text == '\t') text++;
    if (!*text) return 1;
    memset(st, 0, sizeof *st);
    *why = "expected TIME ACTION";
    if (sscanf(text, "%lf %31s%n", &t, action, &used) != 2 || !(t >= 0.0)) return -1;
    st->time = t;
    text += used;
    while (*text == ' ' || *text == '\t') text++;
    *why = "bad arguments";
    if (strcmp(action, "key") == 0) {
        size_t len = strlen(text);
        while (len && (text[len - 1] == ' ' || text[len - 1] == '\t')) text[--len] = '\0';
        st->action = SA_KEY;
        st->key = (int)SDL_GetKeyFromName(text);
        *why = "unknown key name";
        return st->key == SDLK_UNKNOWN ? -1 : 0;
    }
    if (strcmp(action, "down") == 0 || strcmp(action, "up") == 0) {
        st->action = action[0] == 'd' ? SA_DOWN : SA_UP;
        if (sscanf(text, "%63s %d %d %n", arg, &st->x, &st->y, &used) != 3 || text[used]) return -1;
        st->button = parse_button(arg);
        *why = "unknown button (left, middle, right)";
        return st->button ? 0 : -1;
    }
    if (strcmp(action, "motion") == 0) {
        st->action = SA_MOTION;
        return sscanf(text, "%d %d %n", &st->x, &st->y, &used) == 2 && !text[used] ? 0 : -1;
    }
    if (strcmp(action, "wheel") == 0) {
        st->action = SA_WHEEL;
        return sscanf(text, "%d %n", &st->steps, &used) == 1 && !text[used] ? 0 : -1;
    }
    n = strcmp(action, "idle") == 0 ? SA_IDLE : strcmp(action, "busy") == 0 ? SA_BUSY :
        strcmp(action, "quit") == 0 ? SA_QUIT : -1;
    *why = n < 0 ? "unknown action" : "takes no arguments";
    if (n < 0 || *text) return -1;
    st->action = (enum script_action)n;
    return 0;
}

int viewer_script_load(viewer_script *s, const char *path)
{
    FILE *f = fopen(path, "r");
    char line[256];
    int lineno = 0, cap = 0;
    memset(s, 0, sizeof *s);
    s->base_wall = -1.0;
    if (!f) {
        fprintf(stderr, "%s: cannot read %s: %s\n", tool_program_name(), path, strerror(errno));
        return -1;
    }
    while (fgets(line, sizeof line, f)) {
        char *hash = strchr(line, '#'), *nl = strchr(line, '\n');
        const char *why = "";
        script_step st;
        int rc;
        lineno++;
        if (nl) *nl = '\0';
        else if (!feof(f)) { fclose(f); return script_error(path, lineno, "line too long", line); }
        if (hash) *hash = '\0';
        rc = parse_line(line, &st, &why);
        if (rc < 0 || (rc == 0 && s->n && st.time < s->steps[s->n - 1].time)) {
            fclose(f);
            viewer_script_free(s);
            return script_error(path, lineno, rc < 0 ? why : "times must not decrease", line);
        }
        if (rc) continue;
        if (s->n == cap) {
            script_step *p = (script_step *)realloc(s->steps, (size_t)(cap = cap ? 2 * cap : 64) * sizeof *p);
            if (!p) { fclose(f); viewer_script_free(s); return script_error(path, lineno, "out of memory", ""); }
            s->steps = p;
        }
        s->steps[s->n++] = st;
    }
    fclose(f);
    return 0;
}

void viewer_script_free(viewer_script *s)
{
    free(s->steps);
    memset(s, 0, sizeof *s);
}

static void push_key(int key, Uint32 type)
{
    SDL_Event ev;
    memset(&ev, 0, sizeof ev);
    ev.type = type;
    ev.key.timestamp = SDL_GetTicks();
    ev.key.state = type == SDL_KEYDOWN ? SDL_PRESSED : SDL_RELEASED;
    ev.key.keysym.sym = (SDL_Keycode)key;
    ev.key.keysym.scancode = SDL_GetScancodeFromKey((SDL_Keycode)key);
    SDL_PushEvent(&ev);
}

static void push_step(viewer_script *s, const script_step *st)
{
    SDL_Event ev;
    memset(&ev, 0, sizeof ev);
    switch (st->action) {
    case SA_KEY:
        push_key(st->key, SDL_KEYDOWN);
        push_key(st->key, SDL_KEYUP);
        return;
    case SA_DOWN:
    case SA_UP:
        ev.type = st->action == SA_DOWN ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
        ev.button.timestamp = SDL_GetTicks();
        ev.button.button = (Uint8)st->button;
        ev.button.state = st->action == SA_DOWN ? SDL_PRESSED : SDL_RELEASED;
        ev.button.clicks = 1;
        ev.button.x = st->x;
        ev.button.y = st->y;
        if (st->action == SA_DOWN) s->buttons |= SDL_BUTTON(st->button);
        else s->buttons &= ~SDL_BUTTON(st->button);
        s->mouse_x = st->x;
        s->mouse_y = st->y;
        break;
    case SA_MOTION:
        ev.type = SDL_MOUSEMOTION;
        ev.motion.timestamp = SDL_GetTicks();
        ev.motion.state = (Uint32)s->buttons;
        ev.motion.x = st->x;
        ev.motion.y = st->y;
        ev.motion.xrel = st->x - s->mouse_x;
        ev.motion.yrel = st->y - s->mouse_y;
        s->mouse_x = st->x;
        s->mouse_y = st->y;
        break;
    case SA_WHEEL:
        ev.type = SDL_MOUSEWHEEL;
        ev.wheel.timestamp = SDL_GetTicks();
        ev.wheel.y = st->steps;
        ev.wheel.direction = SDL_MOUSEWHEEL_NORMAL;
        break;
    case SA_QUIT:
        ev.type = SDL_QUIT;
        ev.quit.timestamp = SDL_GetTicks();
        break;
    default:
        return;
    }
    SDL_PushEvent(&ev);
}

int viewer_script_step(viewer_script *s, double now_ms, int idle, int busy)
{
    if (s->base_wall < 0.0) s->base_wall = now_ms;
    while (s->next < s->n) {
        const script_step *st = &s->steps[s->next];
        double clock = s->base_time + (now_ms - s->base_wall);
        if (st->time > clock) {
            double wait = st->time - clock;
            return wait < 1.0 ? 1 : (int)wait;
        }
        if (st->action == SA_IDLE || st->action == SA_BUSY) {
            if (!(st->action == SA_IDLE ? idle : busy)) return 0;
            /* the clock went on while waiting: restart it at this step */
            s->base_time = st->time;
            s->base_wall = now_ms;
        } else {
            push_step(s, st);
        }
        s->next++;
        /* one step per pass: the viewer sees each event before the next wait */
        if (st->action != SA_IDLE && st->action != SA_BUSY) return 0;
    }
    return -1;
}

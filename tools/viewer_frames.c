/* viewer_frames.c - see viewer_frames.h.  The callback runs on a library
 * thread: it only copies under the mutex and pushes an SDL event (which SDL
 * allows from any thread); every other SDL call stays on the main thread. */
#include "viewer_frames.h"

#include <stdlib.h>
#include <string.h>

static int on_frame(const isocast_frame_info *info, void *user)
{
    viewer_frames *f = (viewer_frames *)user;
    SDL_Event ev;
    if (info->event != ISOCAST_FRAME_DONE) return 0;
    SDL_LockMutex(f->lock);
    f->finished.id = info->frame_id;
    f->finished.status = info->status;
    f->finished.width = info->width;
    f->finished.height = info->height;
    f->finished.ms = info->stats ? info->stats->time_total_ms : 0.0;
    if (info->status == ISOCAST_OK && info->rgba8) {
        size_t size = (size_t)info->width * info->height * 4;
        if (size > f->rgba_size) {
            uint8_t *p = (uint8_t *)realloc(f->rgba, size);
            if (p) { f->rgba = p; f->rgba_size = size; }
        }
        if (size <= f->rgba_size) {
            memcpy(f->rgba, info->rgba8, size);
            f->has_new = 1;
        }
    }
    SDL_UnlockMutex(f->lock);
    memset(&ev, 0, sizeof ev);
    ev.type = f->done_event;
    SDL_PushEvent(&ev);
    return 0;
}

int viewer_frames_init(viewer_frames *f, isocast_renderer *r)
{
    memset(f, 0, sizeof *f);
    f->renderer = r;
    f->done_event = SDL_RegisterEvents(1);
    f->lock = SDL_CreateMutex();
    return f->done_event == (Uint32)-1 || !f->lock;
}

void viewer_frames_destroy(viewer_frames *f)
{
    if (f->in_flight) {
        isocast_renderer_cancel(f->renderer, f->current.id);
        isocast_renderer_wait(f->renderer, f->current.id, -1);
        f->in_flight = 0;
    }
    if (f->lock) SDL_DestroyMutex(f->lock);
    free(f->rgba);
    memset(f, 0, sizeof *f);
}

isocast_status viewer_frames_start(viewer_frames *f, uint32_t width, uint32_t height, int scale,
                                   uint64_t generation)
{
    isocast_status st;
    uint64_t id = 0;
    if ((st = isocast_renderer_set_int(f->renderer, ISOCAST_PARAM_IMAGE_WIDTH, (int32_t)width)) != ISOCAST_OK ||
        (st = isocast_renderer_set_int(f->renderer, ISOCAST_PARAM_IMAGE_HEIGHT, (int32_t)height)) != ISOCAST_OK)
        return st;
    memset(&f->current, 0, sizeof f->current);
    f->current.width = width;
    f->current.height = height;
    f->current.scale = scale;
    f->current.generation = generation;
    f->cancel_sent = 0;
    f->in_flight = 1;           /* before render(): DONE may arrive before it returns */
    st = isocast_renderer_render(f->renderer, on_frame, f, &id);
    if (st != ISOCAST_OK) {
        f->in_flight = 0;
        return st;
    }
    f->current.id = id;
    return ISOCAST_OK;
}

void viewer_frames_cancel(viewer_frames *f)
{
    if (!f->in_flight || f->cancel_sent) return;
    isocast_renderer_cancel(f->renderer, f->current.id);
    f->cancel_sent = 1;
}

int viewer_frames_ready(viewer_frames *f)
{
    int ready;
    if (!f->in_flight) return 0;
    SDL_LockMutex(f->lock);
    ready = f->finished.id == f->current.id;
    SDL_UnlockMutex(f->lock);
    return ready;
}

viewer_frame viewer_frames_finish(viewer_frames *f)
{
    viewer_frame done = f->current;
    isocast_renderer_wait(f->renderer, f->current.id, -1);
    SDL_LockMutex(f->lock);
    done.status = f->finished.status;
    done.ms = f->finished.ms;
    SDL_UnlockMutex(f->lock);
    f->in_flight = 0;
    return done;
}

int viewer_frames_take(viewer_frames *f, void (*upload)(const uint8_t *rgba, const viewer_frame *frame, void *user),
                       void *user)
{
    int got;
    SDL_LockMutex(f->lock);
    got = f->has_new;
    if (got) {
        viewer_frame fr = f->finished;
        upload(f->rgba, &fr, user);
        f->has_new = 0;
    }
    SDL_UnlockMutex(f->lock);
    return got;
}

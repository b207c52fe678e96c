/* camboost: a sweep over MPI ranks (camboost/sweep.h; compiled only with
 * the CMake option CAMBOOST_MPI).
 *
 * Rank 0 hands out chunks of design indices on request (dynamic load
 * balancing: a rank asks for more when it sends back its records), stores
 * the records by index, journals them and calls the progress callback; the
 * other ranks evaluate their chunks with the settings' OpenMP threads.
 * Between messages rank 0 evaluates designs too, one at a time (so that a
 * request waits at most one design), and polls with short sleeps once
 * nothing is left to hand out. Every record depends only on its index, so
 * the rows are the same for any number of ranks and chunks.
 *
 * Messages (MPI_BYTE): worker -> 0, tag RESULT: uint64 count, count
 * indices, count records (the first message, count 0, is the request);
 * 0 -> worker, tag WORK: uint64 count, count indices (count 0: stop). */
#include <mpi.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sweep_impl.h"

enum { TAG_RESULT = 17, TAG_WORK = 18 };

static int initialised_here;

int cb_sweep_mpi_available(void) { return 1; }

int cb_sweep_mpi_init(int *argc, char ***argv)
{
    /* only under a launcher: a plain run stays a plain process */
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK",
                                       "PMI_SIZE"};
    int launched = 0;
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; i++)
        launched |= getenv(vars[i]) != NULL;
    if (!launched)
        return 0;
    int flag = 0;
    MPI_Initialized(&flag);
    if (flag)
        return 1;
    int provided;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return 0;
    initialised_here = 1;
    return 1;
}

void cb_sweep_mpi_finalize(void)
{
    int fin = 0;
    if (initialised_here && MPI_Finalized(&fin) == MPI_SUCCESS && !fin)
        MPI_Finalize();
    initialised_here = 0;
}

void cb_sweep_mpi_abort(int code)
{
    if (sweep_mpi_active())
        MPI_Abort(MPI_COMM_WORLD, code);
}

int sweep_mpi_active(void)
{
    int flag = 0, fin = 0;
    MPI_Initialized(&flag);
    MPI_Finalized(&fin);
    return flag && !fin && sweep_mpi_size() > 1;
}

int sweep_mpi_rank(void)
{
    int r = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int cb_sweep_mpi_rank(void) { return sweep_mpi_active() ? sweep_mpi_rank() : 0; }

int sweep_mpi_size(void)
{
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

static cb_status master(sweep_ctx *c, cb_error *err)
{
    const size_t esz = cb_sweep_eval_size();
    const int workers = sweep_mpi_size() - 1;
    size_t chunk = c->ntodo / (8 * (size_t)workers);
    if (chunk < 1)
        chunk = 1;
    if (chunk > 64)
        chunk = 64;
    uint64_t *work = malloc((chunk + 1) * sizeof *work);
    size_t cap = 0, pos = 0;
    unsigned char *buf = NULL;
    cb_status st = work ? CB_OK : cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    int active = workers;
    while (active > 0) {
        int flag = 0;
        MPI_Status ms;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &ms);
        if (!flag) {
            if (st == CB_OK && pos < c->ntodo) {
                /* nothing to answer: rank 0 evaluates one design itself, so
                 * N ranks are N evaluators; a request waits at most one
                 * design's time, a small share of a chunk's */
                const size_t i = c->todo[pos++];
                sweep_eval_many(c, &i, 1, NULL);
            } else {
                struct timespec ts = {0, 200000}; /* 0.2 ms */
                nanosleep(&ts, NULL);
            }
            continue;
        }
        int bytes = 0;
        MPI_Get_count(&ms, MPI_BYTE, &bytes);
        if ((size_t)bytes > cap) {
            unsigned char *nb = realloc(buf, (size_t)bytes);
            if (!nb) {
                st = cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
                break; /* MPI_Abort below */
            }
            buf = nb;
            cap = (size_t)bytes;
        }
        MPI_Recv(buf, bytes, MPI_BYTE, ms.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        uint64_t count;
        memcpy(&count, buf, sizeof count);
        const unsigned char *recs = buf + sizeof count + count * sizeof(uint64_t);
        for (uint64_t k = 0; k < count; k++) {
            uint64_t i;
            memcpy(&i, buf + sizeof count + k * sizeof i, sizeof i);
            if (i < c->r->n)
                sweep_store(c, (size_t)i, recs + k * esz);
        }
        size_t m = st == CB_OK && pos < c->ntodo ? c->ntodo - pos : 0;
        if (m > chunk)
            m = chunk;
        if (!work) {
            uint64_t zero = 0;
            MPI_Send(&zero, (int)sizeof zero, MPI_BYTE, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
        } else {
            work[0] = m;
            for (size_t k = 0; k < m; k++)
                work[1 + k] = c->todo[pos + k];
            pos += m;
            MPI_Send(work, (int)((1 + m) * sizeof *work), MPI_BYTE, ms.MPI_SOURCE, TAG_WORK,
                     MPI_COMM_WORLD);
        }
        if (m == 0)
            active--;
    }
    if (active > 0)
        MPI_Abort(MPI_COMM_WORLD, 1);
    free(buf);
    free(work);
    return st;
}

static cb_status worker(sweep_ctx *c, cb_error *err)
{
    const size_t esz = cb_sweep_eval_size();
    uint64_t zero = 0;
    MPI_Send(&zero, (int)sizeof zero, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    unsigned char *in = NULL, *out = NULL;
    size_t in_cap = 0, out_cap = 0;
    size_t *idx = NULL;
    for (;;) {
        MPI_Status ms;
        MPI_Probe(0, TAG_WORK, MPI_COMM_WORLD, &ms);
        int bytes = 0;
        MPI_Get_count(&ms, MPI_BYTE, &bytes);
        if ((size_t)bytes > in_cap) {
            unsigned char *nb = realloc(in, (size_t)bytes);
            if (!nb)
                MPI_Abort(MPI_COMM_WORLD, 1);
            in = nb;
            in_cap = (size_t)bytes;
        }
        MPI_Recv(in, bytes, MPI_BYTE, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        uint64_t count;
        memcpy(&count, in, sizeof count);
        if (count == 0)
            break;
        const size_t need = sizeof count + count * (sizeof(uint64_t) + esz);
        if (need > out_cap) {
            unsigned char *nb = realloc(out, need);
            size_t *ni = realloc(idx, count * sizeof *idx);
            if (ni)
                idx = ni;
            if (!nb || !ni)
                MPI_Abort(MPI_COMM_WORLD, 1);
            out = nb;
            out_cap = need;
        }
        for (uint64_t k = 0; k < count; k++) {
            uint64_t i;
            memcpy(&i, in + sizeof count + k * sizeof i, sizeof i);
            idx[k] = i < c->r->n ? (size_t)i : 0;
        }
        memcpy(out, in, sizeof count + count * sizeof(uint64_t));
        sweep_eval_many(c, idx, (size_t)count, out + sizeof count + count * sizeof(uint64_t));
        MPI_Send(out, (int)need, MPI_BYTE, 0, TAG_RESULT, MPI_COMM_WORLD);
    }
    free(in);
    free(out);
    free(idx);
    (void)err;
    return CB_OK;
}

cb_status sweep_mpi_run(sweep_ctx *c, cb_error *err)
{
    return sweep_mpi_rank() == 0 ? master(c, err) : worker(c, err);
}

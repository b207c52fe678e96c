/* camboost private: the parts of a sweep (camboost/sweep.h) shared by
 * sweep.c (settings, designs, threads, journal), sweep_mpi.c (ranks) and
 * sweep_write.c (files). */
#ifndef CAMBOOST_SWEEP_IMPL_H
#define CAMBOOST_SWEEP_IMPL_H

#include <stddef.h>
#include <stdio.h>

#include "camboost/sweep.h"

/* One run: the settings, the result being filled, the designs still to do. */
typedef struct sweep_ctx {
    const cb_sweep_settings *s;
    cb_sweep_result *r;
    unsigned char *done; /* n flags */
    size_t *todo;        /* indices still to evaluate, ascending */
    size_t ntodo;
    FILE *journal;       /* NULL: none */
    int journal_failed;  /* errno of the first failed write, 0 if none */
} sweep_ctx;

/* Evaluate design i (its values from r->values) into rec
 * (cb_sweep_eval_size() bytes). Thread-safe. */
void sweep_eval_one(const sweep_ctx *c, size_t i, unsigned char *rec);

/* Keep the record of design i: into r->evals, the journal, the progress
 * callback. The caller serialises the calls. */
void sweep_store(sweep_ctx *c, size_t i, const unsigned char *rec);

/* Evaluate idx[0..n-1] with the settings' OpenMP threads; out NULL: store
 * each (sweep_store, serialised here), else into out[k * eval_size]. */
void sweep_eval_many(sweep_ctx *c, const size_t *idx, size_t n, unsigned char *out);

#ifdef CAMBOOST_HAVE_MPI
/* 1 when MPI is initialised with more than one rank. */
int sweep_mpi_active(void);
int sweep_mpi_rank(void);
int sweep_mpi_size(void);
/* Rank 0: hand out c->todo in chunks, store the records that come back;
 * the other ranks: evaluate the chunks they get. */
cb_status sweep_mpi_run(sweep_ctx *c, cb_error *err);
#endif

#endif

-- How long each done job ran on its worker (µs), as the worker reports it
-- (`JobResult::run_us`). A worker that leases ahead of a free slot (prefetch)
-- holds a lease before it starts the job, so finished_ms - leased_ms is the
-- job's time plus its wait in the worker's queue. NULL when the worker did not say.
ALTER TABLE jobs ADD COLUMN run_us INTEGER;

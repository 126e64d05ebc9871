-- The analysis build a study is pinned to: set in the transaction that stores its
-- first result from a versioned worker (`rotor-worker --version`; a result from a
-- worker that names no build, `unversioned`, pins nothing), cleared by
-- `POST /v1/studies/{id}/unpin` (admin). Its jobs then go only to workers of that
-- build. Before this column the pin was derived from jobs.analysis at start-up,
-- which made an unversioned result a pin nobody could undo; the backfill keeps
-- every existing study's versioned pin and drops the unversioned ones.
ALTER TABLE studies ADD COLUMN analysis TEXT;
UPDATE studies SET analysis = (
    SELECT MIN(j.analysis) FROM jobs j
    WHERE j.study_id = studies.id AND j.analysis IS NOT NULL AND j.analysis != 'unversioned'
);

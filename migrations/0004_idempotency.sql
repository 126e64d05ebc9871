-- The client's Idempotency-Key of POST /v1/studies: a retried creation with the
-- same key and the same spec returns the study the first one created (no
-- duplicate when the first answer was lost); the same key with another spec is a
-- conflict. NULL for studies created without one.
ALTER TABLE studies ADD COLUMN idempotency_key TEXT;
CREATE UNIQUE INDEX studies_idempotency_key ON studies (idempotency_key)
    WHERE idempotency_key IS NOT NULL;

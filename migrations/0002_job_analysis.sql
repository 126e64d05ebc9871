-- The analysis build that produced a done job's output (the worker's analysis id,
-- `rotor-worker --version`). A study's jobs all come from one build: its first
-- stored result pins the study to that build (scheduler/live.rs), and a restart
-- recovers the pin from these values.
ALTER TABLE jobs ADD COLUMN analysis TEXT;

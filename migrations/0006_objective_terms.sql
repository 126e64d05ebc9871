-- Several flight conditions per study (issue 18): a design's objective at each
-- condition (ζ_P, 1/s), JSON array in the study's order. The views show them side
-- by side; a worst-case objective's bound formulation fits them one by one. NULL
-- for a one-condition study, whose designs keep exactly the columns they had.
ALTER TABLE designs ADD COLUMN objective_terms TEXT;

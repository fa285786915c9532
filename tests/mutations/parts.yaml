# Mutations of the printed parts' checks (docs/build.md, "Printed parts"). Each is killed by
# the tests it names.
mutations:
  - id: parts-bed-fit-unchecked
    mechanism: a printed part larger than the print bed (220 x 220 x 250 mm) in its print orientation is reported as not fitting, and robobk parts exits 1
    file: robobk/parts/build.py
    find: |
        return sx <= bx and sy <= by and size[2] <= bed[2]
    replace: |
        return True
    kills:
      - tests/robobk/test_parts.py::test_the_bed_check_turns_a_part_on_the_bed_but_refuses_one_too_large
      - tests/robobk/test_parts.py::test_a_part_larger_than_the_bed_is_reported_not_fitting
  - id: parts-printed-model-stamp-unchecked
    mechanism: the committed printed arm (models/printed) is refused as out of date when arm.yaml, parts.yaml or the parts code changed since it was generated
    file: verification/model/printed.py
    find: |
                 doc["stamp"] == stamp, doc["stamp"][:12], stamp[:12])
    replace: |
                 True, doc["stamp"][:12], stamp[:12])
    kills:
      - tests/robobk/test_parts.py::test_verify_model_refuses_a_stale_printed_model

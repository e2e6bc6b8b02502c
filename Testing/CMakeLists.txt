# project-level tests

# Filled in by the work on this folder.

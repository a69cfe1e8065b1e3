"""Requirements, test legs and test cases of the PSC, with a change history."""

"""REST API of the requirements_db app: requirements, test plan, evidence, status roll-up."""

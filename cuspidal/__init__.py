"""Command-line front end and the parameter-space atlas of the cuspidal3r toolkit."""

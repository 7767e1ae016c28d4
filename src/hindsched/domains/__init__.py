"""Domains: the contingency domains, the assembly HTN template and .fjs reading."""

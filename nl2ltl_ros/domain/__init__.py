"""Task domains as data: APs, LTL structures, syntaxes (see ``config/domains``)."""

from .loader import DomainError, domain_from_dict, list_domains, load_domain
from .model import AtomicProposition, Domain, Structure, Syntax

__all__ = [
    "AtomicProposition", "Domain", "DomainError", "Structure", "Syntax",
    "domain_from_dict", "list_domains", "load_domain",
]
